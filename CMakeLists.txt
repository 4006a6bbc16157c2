cmake_minimum_required(VERSION 3.25)
project(thinobs VERSION 0.2.0 LANGUAGES CXX)

# Release unless the user asks otherwise: the tool is judged by its speed.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(THINOBS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(THINOBS_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(BUILD_SHARED_LIBS "Build libthinobs as a shared library (else static; position-independent either way)" OFF)
set(THINOBS_WITH_OPENCL AUTO CACHE STRING "The OpenCL backend: ON, OFF or AUTO (when the OpenCL headers and loader are found)")
set(THINOBS_WITH_OPENMP AUTO CACHE STRING "OpenMP threads in the stages and the detector: ON, OFF or AUTO")
set_property(CACHE THINOBS_WITH_OPENCL PROPERTY STRINGS ON OFF AUTO)
set_property(CACHE THINOBS_WITH_OPENMP PROPERTY STRINGS ON OFF AUTO)
set(THINOBS_WITH_ROS AUTO CACHE STRING "ROS 1 tools (thinobs bag): ON, OFF or AUTO (when Debian's ROS 1 packages are found)")
set_property(CACHE THINOBS_WITH_ROS PROPERTY STRINGS ON OFF AUTO)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/Warnings.cmake)
include(cmake/SimdTargets.cmake)
include(cmake/Sanitizers.cmake)
# No fused multiply-add contraction: the backends must round alike, so that
# float decisions (which pixel a search visits) agree bit for bit.
add_compile_options(-ffp-contract=off)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d video videoio highgui)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(xsimd 8 REQUIRED)

# An optional part: ON requires it, AUTO takes it when found, OFF leaves it out.
macro(thinobs_optional name package)
  if(THINOBS_WITH_${name} STREQUAL "OFF")
    set(THINOBS_${name}_BUILT 0)
  else()
    if(THINOBS_WITH_${name} STREQUAL "ON")
      find_package(${package} ${ARGN} REQUIRED)
    else()
      find_package(${package} ${ARGN})
    endif()
    if(${package}_FOUND)
      set(THINOBS_${name}_BUILT 1)
    else()
      set(THINOBS_${name}_BUILT 0)
    endif()
  endif()
  message(STATUS "thinobs with ${name}: ${THINOBS_${name}_BUILT}")
endmacro()
thinobs_optional(OPENCL OpenCL 1.2)   # kernels/: the ICD loader (PoCL or a GPU's driver at run time)
thinobs_optional(OPENMP OpenMP COMPONENTS CXX)
thinobs_optional(ROS Ros1)            # tools/ros/: cmake/FindRos1.cmake
if(NOT THINOBS_OPENMP_BUILT)
  add_compile_options(-Wno-unknown-pragmas)  # the `#pragma omp` loops run serially
endif()
# The commit this build is from, for `thinobs --version` and summary.json
# (configured again when the checkout's HEAD moves; "unknown" outside git).
set(THINOBS_GIT_COMMIT "unknown")
find_package(Git QUIET)
if(GIT_FOUND AND IS_DIRECTORY ${PROJECT_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND ${GIT_EXECUTABLE} symbolic-ref -q HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE branch OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(commit)
    set(THINOBS_GIT_COMMIT ${commit})
  endif()
  foreach(f HEAD packed-refs ${branch})
    if(EXISTS ${PROJECT_SOURCE_DIR}/.git/${f})
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/.git/${f})
    endif()
  endforeach()
endif()
configure_file(cmake/build_config.hpp.in ${PROJECT_BINARY_DIR}/generated/host/build_config.hpp @ONLY)

# The library a robot links: data types, the sequence reader, rectification,
# the estimation (tracking, inverse depth, motion prior), the pipeline (the
# detector, labelling, the sonar rule, the configuration) and the stages'
# backends: ref/, simd/ (chosen at run time) and the OpenCL kernels.
# Each object before those it calls, the copies last: a static link then takes
# the baseline's objects first, and where a copy and the baseline both hold an
# inline function (a std::vector member), the baseline's is the one kept
# (tests/simd_isolation.sh checks the program and the library).
set(thinobs_simd_sources simd/backend.cpp simd/edges.cpp simd/distance.cpp simd/search.cpp)
add_library(thinobs
  host/io/calibration.cpp
  host/io/csv.cpp
  host/io/sensor_yaml.cpp
  host/io/sequence.cpp
  host/io/rectify.cpp
  host/loop_threads.cpp
  host/estimation/edge_threshold.cpp
  host/estimation/motion_prior.cpp
  host/estimation/gyro_bias.cpp
  host/estimation/inverse_depth.cpp
  host/estimation/tracker.cpp
  host/estimation/image_noise.cpp
  host/pipeline/sonar_alarm.cpp
  host/pipeline/labelling.cpp
  host/pipeline/stereo_match.cpp
  host/pipeline/vision_check.cpp
  host/pipeline/detector.cpp
  host/pipeline/sequence_feed.cpp
  host/pipeline/streaming_detector.cpp
  host/pipeline/config.cpp
  host/pipeline/backends.cpp
  stages/stages.cpp
  stages/timeline.cpp
  ref/edges.cpp
  ref/distance.cpp
  ref/search.cpp
  ref/backend.cpp
  simd/dispatch.cpp
  ${thinobs_simd_sources}
)
add_library(thinobs::thinobs ALIAS thinobs)
set_target_properties(thinobs PROPERTIES POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(thinobs PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/thinobs>)
# One alignment of Eigen's fixed-size members in the public structs whatever
# a program's -m flags (AVX would make it 32): the layout the library has.
target_compile_definitions(thinobs PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=16)
target_link_libraries(thinobs PUBLIC Eigen3::Eigen opencv_core opencv_imgproc
                      PRIVATE opencv_imgcodecs opencv_calib3d yaml-cpp Threads::Threads)
# Headers only: Debian's xsimd target names an "xtl" library that does not exist.
target_include_directories(thinobs SYSTEM PRIVATE ${xsimd_INCLUDE_DIRS})
set(THINOBS_PC_LIBS_PRIVATE "-lyaml-cpp -lopencv_imgcodecs -lopencv_calib3d -lpthread")
if(THINOBS_OPENMP_BUILT)
  target_link_libraries(thinobs PRIVATE OpenMP::OpenMP_CXX)
  string(APPEND THINOBS_PC_LIBS_PRIVATE " -fopenmp")
endif()
if(THINOBS_OPENCL_BUILT)
  include(cmake/EmbedKernels.cmake)
  thinobs_embed_kernels(${PROJECT_BINARY_DIR}/generated/kernel_source.cpp)
  target_sources(thinobs PRIVATE
    kernels/device.cpp
    kernels/program.cpp
    kernels/buffers.cpp
    kernels/edges.cpp
    kernels/distance.cpp
    kernels/search.cpp
    kernels/backend.cpp
    ${PROJECT_BINARY_DIR}/generated/kernel_source.cpp)
  target_link_libraries(thinobs PRIVATE OpenCL::OpenCL)
  string(APPEND THINOBS_PC_LIBS_PRIVATE " -lOpenCL")
endif()
thinobs_add_simd_copies(thinobs ${thinobs_simd_sources})
thinobs_warnings(thinobs)

# The tools around the detector: scene generator, evaluator, SGBM baseline.
# A library of its own so that tests and benchmarks call the same code as the
# CLI; not installed: a robot links thinobs alone.
add_library(thinobs_tools STATIC
  tools/synth/scene.cpp
  tools/synth/scenes.cpp
  tools/synth/texture.cpp
  tools/synth/raycast.cpp
  tools/synth/render.cpp
  tools/synth/trajectory.cpp
  tools/synth/sensors.cpp
  tools/synth/imaging.cpp
  tools/synth/sequence_writer.cpp
  tools/eval/metrics.cpp
  tools/eval/evaluate.cpp
  tools/eval/report.cpp
  tools/eval/plot.cpp
  tools/baseline/sgbm.cpp
  tools/eval/thin_structures.cpp
  tools/import_middlebury.cpp
  tools/io/edge_list.cpp
  tools/io/pfm.cpp
  tools/io/point_cloud.cpp
  tools/io/results.cpp
  tools/run.cpp
)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# Edge lists (.npz). By pkg-config: Debian's libzip CMake file names zipcmp, which is another package.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
target_link_libraries(thinobs_tools PUBLIC thinobs ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json Threads::Threads PkgConfig::LIBZIP)
thinobs_warnings(thinobs_tools)

add_executable(thinobs_cli tools/main.cpp tools/synth_cli.cpp tools/demo.cpp tools/live.cpp)
set_target_properties(thinobs_cli PROPERTIES OUTPUT_NAME thinobs)
target_link_libraries(thinobs_cli PRIVATE thinobs_tools CLI11::CLI11)
target_compile_definitions(thinobs_cli PRIVATE THINOBS_CLI_WITH_ROS=${THINOBS_ROS_BUILT})
thinobs_warnings(thinobs_cli)

# ROS 1 (tools/ros/): `thinobs bag` and the node thinobs_ros, with its launch files.
if(THINOBS_ROS_BUILT)
  add_library(thinobs_ros1 STATIC tools/ros/messages.cpp tools/ros/bag.cpp)
  target_link_libraries(thinobs_ros1 PUBLIC thinobs_tools Ros1::Ros1)
  thinobs_warnings(thinobs_ros1)
  target_link_libraries(thinobs_cli PRIVATE thinobs_ros1)
  add_executable(thinobs_ros tools/ros/node.cpp)
  target_link_libraries(thinobs_ros PRIVATE thinobs_ros1)
  thinobs_warnings(thinobs_ros)
  set_target_properties(thinobs_ros PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  # A ROS package for roslaunch: package.xml, launch/ and a link to the node,
  # in the build tree (build/ros/thinobs, for the tests) and installed (share/thinobs).
  set(ros_package ${PROJECT_BINARY_DIR}/ros/thinobs)
  configure_file(cmake/package.xml.in ${ros_package}/package.xml @ONLY)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/launch ${ros_package}/launch SYMBOLIC)
  add_custom_command(TARGET thinobs_ros POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:thinobs_ros> ${ros_package}/thinobs_ros)
  install(TARGETS thinobs_ros RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${ros_package}/package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/thinobs)
  install(DIRECTORY launch DESTINATION ${CMAKE_INSTALL_DATADIR}/thinobs)
  install(CODE "file(CREATE_LINK ../../${CMAKE_INSTALL_BINDIR}/thinobs_ros
    \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/thinobs/thinobs_ros\" SYMBOLIC)")
endif()

# A long run's memory, frame after frame (tools/scripts/soak.sh).
add_executable(thinobs_soak tools/soak.cpp)
target_link_libraries(thinobs_soak PRIVATE thinobs)
thinobs_warnings(thinobs_soak)

# cmake --install: the library, its headers under include/thinobs/ (included
# as "host/pipeline/detector.hpp", as in the tree), the CMake package
# (thinobs::thinobs), pkg-config's thinobs.pc and the thinobs program.
install(TARGETS thinobs EXPORT thinobsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The installed program finds a shared libthinobs beside it, wherever the prefix is.
set_target_properties(thinobs_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS thinobs_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY host stages DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/thinobs FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/generated/host/build_config.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/thinobs/host)
foreach(backend ref simd kernels)  # each backend's factory, nothing of its inside
  install(FILES ${backend}/backend.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/thinobs/${backend})
endforeach()
set(thinobs_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/thinobs)
install(EXPORT thinobsTargets NAMESPACE thinobs:: DESTINATION ${thinobs_cmake_dir})
configure_package_config_file(cmake/thinobsConfig.cmake.in ${PROJECT_BINARY_DIR}/thinobsConfig.cmake
                              INSTALL_DESTINATION ${thinobs_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/thinobsConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/thinobsConfig.cmake ${PROJECT_BINARY_DIR}/thinobsConfigVersion.cmake
        DESTINATION ${thinobs_cmake_dir})
# thinobs.pc: everything filled in now but the prefix, which is the one
# cmake --install is given.
set(THINOBS_PC_PREFIX "@THINOBS_PC_PREFIX@")
configure_file(cmake/thinobs.pc.in ${PROJECT_BINARY_DIR}/thinobs.pc.in @ONLY)
install(CODE "set(THINOBS_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  configure_file(${PROJECT_BINARY_DIR}/thinobs.pc.in \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig/thinobs.pc\" @ONLY)")

if(THINOBS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(THINOBS_FUZZ)
    add_subdirectory(tests/fuzz)
  endif()
endif()
if(THINOBS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
