<!-- thinobs_ros on a EuRoC MAV bag (/cam0/image_raw, /cam1/image_raw, /imu0), docs/ROS.md:
       roslaunch thinobs euroc.launch mav0:=.../V1_01_easy/mav0
       rosbag play V1_01_easy.bag
     mav0: the dataset's mav0/ folder, whose sensor.yaml files are the calibration. -->
<launch>
  <arg name="mav0" doc="the EuRoC sequence's mav0/ folder (cam0, cam1 and imu0 sensor.yaml)"/>
  <arg name="config" default=""/>
  <arg name="backend" default="simd"/>
  <include file="$(dirname)/thinobs.launch">
    <arg name="calibration" value="$(arg mav0)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="backend" value="$(arg backend)"/>
  </include>
</launch>
