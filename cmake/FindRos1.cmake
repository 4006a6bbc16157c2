# ROS 1 as Debian 12 packages it (libroscpp-dev, librosbag-dev,
# libmessage-filters-dev, libimage-transport-dev, libtf2-ros-dev and the
# message packages), found without catkin: defines Ros1::Ros1 and Ros1_FOUND.
# Debian's rosbag_storage.pc names a pluginlib.pc that its pluginlib (ROS 2's)
# does not ship, and rosbag's headers include ROS 2's pluginlib, class_loader,
# rcpputils, rcutils and ament_index_cpp from /usr/include/<name>/: those
# folders and libraries are added here.
set(_ros1_vars)
foreach(header rosbag/bag.h ros/ros.h ros/time.h message_filters/time_synchronizer.h image_transport/image_transport.h
               tf2_ros/transform_listener.h sensor_msgs/Image.h sensor_msgs/Imu.h sensor_msgs/Range.h
               sensor_msgs/PointCloud2.h sensor_msgs/CameraInfo.h nav_msgs/Odometry.h geometry_msgs/PoseStamped.h
               std_msgs/Bool.h tf2_msgs/TFMessage.h diagnostic_msgs/DiagnosticArray.h)
  string(MAKE_C_IDENTIFIER ${header} id)
  find_path(Ros1_${id}_INCLUDE_DIR ${header})
  list(APPEND _ros1_vars Ros1_${id}_INCLUDE_DIR)
endforeach()
set(_ros1_extra_includes)
foreach(pair pluginlib:pluginlib/class_loader.hpp class_loader:class_loader/multi_library_class_loader.hpp
             rcpputils:rcpputils/shared_library.hpp rcutils:rcutils/types.h
             ament_index_cpp:ament_index_cpp/get_package_prefix.hpp)
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 name)
  list(GET parts 1 header)
  find_path(Ros1_${name}_INCLUDE_DIR ${header} PATH_SUFFIXES ${name})
  list(APPEND _ros1_vars Ros1_${name}_INCLUDE_DIR)
  list(APPEND _ros1_extra_includes ${Ros1_${name}_INCLUDE_DIR})
endforeach()
set(_ros1_libraries)
foreach(lib rosbag rosbag_storage roscpp roscpp_serialization rostime cpp_common rosconsole xmlrpcpp message_filters
            image_transport tf2_ros tf2 actionlib console_bridge class_loader ament_index_cpp rcpputils rcutils
            boost_thread boost_system)
  find_library(Ros1_${lib}_LIBRARY ${lib})
  list(APPEND _ros1_vars Ros1_${lib}_LIBRARY)
  list(APPEND _ros1_libraries ${Ros1_${lib}_LIBRARY})
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Ros1 REQUIRED_VARS ${_ros1_vars})
if(Ros1_FOUND AND NOT TARGET Ros1::Ros1)
  add_library(Ros1::Ros1 INTERFACE IMPORTED)
  set_target_properties(Ros1::Ros1 PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${Ros1_rosbag_bag_h_INCLUDE_DIR};${_ros1_extra_includes}"
                                              INTERFACE_LINK_LIBRARIES "${_ros1_libraries}")
endif()
