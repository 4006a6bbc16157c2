cmake_minimum_required(VERSION 3.25)
project(thinobs VERSION 0.1.0 LANGUAGES CXX)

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

include(cmake/Warnings.cmake)
include(cmake/SimdArch.cmake)
include(cmake/Sanitizers.cmake)
# No fused multiply-add contraction: the backends must round alike, so that
# float decisions (which pixel a search visits) agree bit for bit.
add_compile_options(-ffp-contract=off)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d video)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(xsimd 8 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)  # simd/: its stages over all cores
find_package(OpenCL 1.2 REQUIRED)             # kernels/: the ICD loader (PoCL or a GPU's driver at run time)

include(cmake/EmbedKernels.cmake)
thinobs_embed_kernels(${CMAKE_BINARY_DIR}/generated/kernel_source.cpp)

# The library a robot links: data types, the data contract, rectification,
# the sonar rule, the data-parallel stages (ref/, simd/ and the OpenCL kernels
# with their host glue) and the detector.
add_library(thinobs STATIC
  host/io/csv.cpp
  host/io/pfm.cpp
  host/io/sensor_yaml.cpp
  host/io/sequence.cpp
  host/io/results.cpp
  host/rectify.cpp
  host/sonar_alarm.cpp
  host/error.cpp
  host/stages.cpp
  host/edge_threshold.cpp
  host/motion_prior.cpp
  host/gyro_bias.cpp
  host/inverse_depth.cpp
  host/tracker.cpp
  host/image_noise.cpp
  host/labelling.cpp
  host/stereo_match.cpp
  host/vision_check.cpp
  host/detector.cpp
  host/config.cpp
  ref/edges.cpp
  ref/distance.cpp
  ref/search.cpp
  ref/backend.cpp
  simd/edges.cpp
  simd/distance.cpp
  simd/search.cpp
  simd/backend.cpp
  host/opencl/device.cpp
  host/opencl/program.cpp
  host/opencl/backend.cpp
  ${CMAKE_BINARY_DIR}/generated/kernel_source.cpp
  host/backend.cpp
)
target_include_directories(thinobs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(thinobs PUBLIC Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  OpenCL::OpenCL)
# Headers only: Debian's xsimd target names an "xtl" library that does not exist.
target_include_directories(thinobs SYSTEM PUBLIC ${xsimd_INCLUDE_DIRS})
thinobs_warnings(thinobs)

# The tools around the detector: scene generator, evaluator, SGBM baseline.
# A library of its own so that tests and benchmarks call the same code as the CLI.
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
  tools/run.cpp
)
target_link_libraries(thinobs_tools PUBLIC thinobs Threads::Threads)
thinobs_warnings(thinobs_tools)

add_executable(thinobs_cli tools/main.cpp tools/synth_cli.cpp tools/demo.cpp)
set_target_properties(thinobs_cli PROPERTIES OUTPUT_NAME thinobs)
target_link_libraries(thinobs_cli PRIVATE thinobs_tools CLI11::CLI11)
thinobs_warnings(thinobs_cli)

# A long run's memory, frame after frame (tools/soak.sh).
add_executable(thinobs_soak tools/soak.cpp)
target_link_libraries(thinobs_soak PRIVATE thinobs)
thinobs_warnings(thinobs_soak)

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
