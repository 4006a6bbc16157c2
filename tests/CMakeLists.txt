find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(thinobs_tests
  test_csv.cpp
  test_pfm.cpp
  test_sensor_yaml.cpp
  test_sequence.cpp
  test_rectify.cpp
  test_sonar_alarm.cpp
  test_synth.cpp
  test_eval.cpp
  test_sgbm.cpp
  test_ref_edges.cpp
  test_image_noise.cpp
  test_ref_distance.cpp
  test_ref_search.cpp
  test_motion_prior.cpp
  test_gyro_bias.cpp
  test_inverse_depth.cpp
  test_edge_threshold.cpp
  test_tracker.cpp
  test_loop_threads.cpp
  test_labelling.cpp
  test_stereo_match.cpp
  test_config.cpp
  test_detector.cpp
  test_simd.cpp
  test_rounded_arithmetic.cpp
  test_backend_equivalence.cpp
  test_allocations.cpp
  test_results.cpp
  test_streaming.cpp
  test_outputs.cpp
  test_environment.cpp
)
if(THINOBS_OPENCL_BUILT)
  target_sources(thinobs_tests PRIVATE test_opencl.cpp test_opencl_small.cpp test_opencl_rounding.cpp
                                       test_kernel_targets.cpp)
  # The kernels compiled for GPU targets (SPIR, PTX, GCN) by clang, which setup installs for the tests.
  find_program(THINOBS_KERNEL_CLANG NAMES clang-14 clang-15 clang DOC "clang that compiles the kernels for GPU targets")
  if(NOT THINOBS_KERNEL_CLANG)
    set(THINOBS_KERNEL_CLANG "")
  endif()
  target_compile_definitions(thinobs_tests PRIVATE THINOBS_KERNEL_CLANG="${THINOBS_KERNEL_CLANG}")
endif()
target_link_libraries(thinobs_tests PRIVATE thinobs_tools GTest::gtest_main)
if(THINOBS_ROS_BUILT)
  target_sources(thinobs_tests PRIVATE test_ros_messages.cpp)
  target_link_libraries(thinobs_tests PRIVATE thinobs_ros1)
endif()
if(THINOBS_OPENMP_BUILT)
  target_link_libraries(thinobs_tests PRIVATE OpenMP::OpenMP_CXX)  # the tests that vary the thread count
endif()
target_compile_definitions(thinobs_tests PRIVATE THINOBS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The sequences the tests render are kept on disk under a key of the
# generator's sources (re-configured when one changes). The sanitizer build
# names the plain build's folder: under AddressSanitizer rendering takes
# minutes where it took seconds, and the sequences are the same inputs.
file(GLOB generator_sources ${PROJECT_SOURCE_DIR}/tools/synth/*.cpp ${PROJECT_SOURCE_DIR}/tools/synth/*.hpp
     ${PROJECT_SOURCE_DIR}/host/io/*.cpp ${PROJECT_SOURCE_DIR}/host/types.hpp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${generator_sources})
set(generator_digests "")
foreach(source ${generator_sources})
  file(SHA1 ${source} digest)
  string(APPEND generator_digests ${digest})
endforeach()
string(SHA1 generator_key "${generator_digests}")
set(THINOBS_TEST_SEQUENCES ${CMAKE_BINARY_DIR}/test-tmp/sequences CACHE PATH
    "where the tests keep the sequences they render (the sanitizer build names the plain build's)")
target_compile_definitions(thinobs_tests PRIVATE THINOBS_TEST_SEQUENCES="${THINOBS_TEST_SEQUENCES}/${generator_key}")
thinobs_warnings(thinobs_tests)
# OpenCL programs and the generated test sequences are kept inside the build
# tree, never in the user's home or /tmp.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-tmp ${CMAKE_BINARY_DIR}/pocl-cache)
# Where a test's scratch files and PoCL's compiled kernels go, set inside
# the test process (test_environment.cpp): gtest_discover_tests passes one
# environment variable whole, and the sanitizer build needs that one.
target_compile_definitions(thinobs_tests PRIVATE THINOBS_TEST_TMPDIR="${CMAKE_BINARY_DIR}/test-tmp"
                           THINOBS_POCL_CACHE_DIR="${CMAKE_BINARY_DIR}/pocl-cache")
# A test that hangs fails after 15 minutes (the longest takes about one).
if(THINOBS_SANITIZE)
  # Every test of the suite, labelled `sanitize`. Third-party reports only
  # (sanitizers/lsan.supp says which leaks), compiled in.
  file(READ sanitizers/lsan.supp lsan_suppressions)
  configure_file(sanitizers/lsan_defaults.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/lsan_defaults.cpp @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS sanitizers/lsan.supp)
  target_sources(thinobs_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/lsan_defaults.cpp)
  # PoCL compiles kernels with libclang-cpp, which frees with free() what it
  # got from operator new. Clang 14's AddressSanitizer cannot suppress that
  # report by library, so the tests that build OpenCL programs run without
  # the mismatch check; every other test keeps it.
  gtest_discover_tests(thinobs_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-*OpenCl*:*opencl*" PROPERTIES LABELS sanitize TIMEOUT 900)
  gtest_discover_tests(thinobs_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "*OpenCl*:*opencl*"
    PROPERTIES ENVIRONMENT "ASAN_OPTIONS=alloc_dealloc_mismatch=0" LABELS sanitize TIMEOUT 900)
else()
  gtest_discover_tests(thinobs_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endif()

# The kernels built as for a device that rounds division and square root 3
# ulp off (test_opencl_rounding.cpp, skipped without the variable): they
# divide in integers there, and stages and detector give ref/'s bits.
if(THINOBS_OPENCL_BUILT)
  set(rounding_environment "THINOBS_OPENCL_ROUNDING_ULPS=3")
  if(THINOBS_SANITIZE)
    list(APPEND rounding_environment "ASAN_OPTIONS=alloc_dealloc_mismatch=0")
  endif()
  add_test(NAME opencl_rounded_off_3_ulps COMMAND thinobs_tests --gtest_filter=OpenClRoundedOff.*)
  set_tests_properties(opencl_rounded_off_3_ulps PROPERTIES ENVIRONMENT "${rounding_environment}" TIMEOUT 900
                       FAIL_REGULAR_EXPRESSION "SKIPPED")
endif()

add_test(NAME cli_help COMMAND thinobs_cli --help)
# A bare `thinobs` prints the help (and succeeds); --version names the build.
add_test(NAME cli_bare_prints_the_help COMMAND thinobs_cli)
set_tests_properties(cli_bare_prints_the_help PROPERTIES PASS_REGULAR_EXPRESSION "Usage: thinobs .*SUBCOMMAND")
add_test(NAME cli_version COMMAND thinobs_cli --version)
set_tests_properties(cli_version PROPERTIES
  PASS_REGULAR_EXPRESSION "thinobs [0-9]+\\.[0-9]+\\.[0-9]+ \\(commit ([0-9a-f]+|unknown)\\)")
add_test(NAME cli_synth_list COMMAND thinobs_cli synth --list)
set_tests_properties(cli_synth_list PROPERTIES PASS_REGULAR_EXPRESSION "white_wall")

# A malformed calibration stops the command before any work, naming file and line.
add_test(NAME cli_bad_sensor_yaml_is_named
  COMMAND thinobs_cli sgbm ${CMAKE_CURRENT_SOURCE_DIR}/data/broken-sequence -o ${CMAKE_BINARY_DIR}/test-tmp/broken-out)
set_tests_properties(cli_bad_sensor_yaml_is_named PROPERTIES
  PASS_REGULAR_EXPRESSION "error: .*broken-sequence/mav0/cam0/sensor.yaml:[0-9]+")

# So does a --calib file of neither format.
add_test(NAME cli_bad_calibration_says_why
         COMMAND thinobs_cli run ${CMAKE_CURRENT_SOURCE_DIR}/data/euroc-v1-01-excerpt -o ${CMAKE_CURRENT_BINARY_DIR}/cli_calib
                 --calib ${CMAKE_CURRENT_SOURCE_DIR}/data/euroc-v1-01-excerpt/mav0/cam0/data.csv)
set_tests_properties(cli_bad_calibration_says_why PROPERTIES
                     PASS_REGULAR_EXPRESSION "error: .*cam0/data.csv: neither a Kalibr camchain")

# --device without the OpenCL backend would be ignored: it stops instead.
add_test(NAME cli_device_needs_opencl
  COMMAND thinobs_cli run ${CMAKE_CURRENT_SOURCE_DIR}/data/broken-sequence -o ${CMAKE_BINARY_DIR}/test-tmp/device-out --device 0:0)
set_tests_properties(cli_device_needs_opencl PROPERTIES PASS_REGULAR_EXPRESSION "--device: names an OpenCL device: it needs --backend opencl")

# The OpenCL devices --device can name (PoCL's CPU device where tools/scripts/setup.sh
# installed it), or that there is no OpenCL in this build.
add_test(NAME cli_devices COMMAND thinobs_cli devices)
if(THINOBS_OPENCL_BUILT)
  set(devices_regex "[0-9]+:[0-9]+  .*compute units")
else()
  set(devices_regex "built without it")
endif()
set_tests_properties(cli_devices PROPERTIES PASS_REGULAR_EXPRESSION "${devices_regex}"
  ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache")

# One binary for AVX2 and AVX-512 machines: the simd copies' instructions stay in them.
if(THINOBS_SIMD_TARGETS)
  if(BUILD_SHARED_LIBS)
    add_test(NAME simd_isolation_library COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simd_isolation.sh $<TARGET_FILE:thinobs>)
  endif()
  add_test(NAME simd_isolation_program COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simd_isolation.sh $<TARGET_FILE:thinobs_cli>)
endif()

# A shell script of tests/ that drives the programs end to end: it passes
# when its output says so (`pass`, a regular expression).
function(thinobs_script_test name script pass timeout)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout} PASS_REGULAR_EXPRESSION "${pass}"
                       ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache")
endfunction()

# The installed package: examples/minimal against it, alarms equal to thinobs run's.
# thinobs live on video files of a generated sequence: the alarms of thinobs
# run. Neither under the sanitizers: the install builds a second project, and
# live's four whole runs of the program take over ten minutes there (the
# detector they run is under the sanitizers in the suite already).
if(NOT THINOBS_SANITIZE)
  thinobs_script_test(install_and_link_the_package install/test_install.sh "alarms equal thinobs run's" 900
                      ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/install $<BOOL:${BUILD_SHARED_LIBS}>)
  thinobs_script_test(live_video_gives_the_runs_alarms live/test_live.sh "live alarms equal thinobs run's" 600
                      $<TARGET_FILE:thinobs_cli> ${CMAKE_BINARY_DIR}/test-tmp/live)
endif()

# The kernels on oclgrind (CTest label `oclgrind`, tests/oclgrind/README.md):
# races, out-of-bounds accesses and API errors with the gpu shape's
# work-groups of 32, 64, 128 and 256 work-items, uninitialised values with
# 128. Not under the sanitizers: oclgrind preloads its runtime, and
# AddressSanitizer must come first.
if(THINOBS_OPENCL_BUILT AND NOT THINOBS_SANITIZE)
  find_program(THINOBS_OCLGRIND oclgrind DOC "the OpenCL device simulator of the oclgrind tests")
  if(THINOBS_OCLGRIND)
    set(oclgrind_tests "")
    foreach(group 32 64 128 256)
      thinobs_script_test(oclgrind_races_and_bounds_${group} oclgrind/check.sh "nothing reported" 900
                          ${THINOBS_OCLGRIND} $<TARGET_FILE:thinobs_tests> ${group}
                          ${CMAKE_BINARY_DIR}/test-tmp/oclgrind/races_${group}.log --data-races --check-api)
      list(APPEND oclgrind_tests oclgrind_races_and_bounds_${group})
    endforeach()
    thinobs_script_test(oclgrind_uninitialized_values oclgrind/check.sh "nothing reported" 1800
                        ${THINOBS_OCLGRIND} $<TARGET_FILE:thinobs_tests> 128
                        ${CMAKE_BINARY_DIR}/test-tmp/oclgrind/uninitialized.log --uninitialized --check-api)
    list(APPEND oclgrind_tests oclgrind_uninitialized_values)
    set_tests_properties(${oclgrind_tests} PROPERTIES LABELS oclgrind)
  endif()
endif()

# ROS 1 builds: thinobs bag export and import give the sequence back; the
# node on a bag played at half its rate gives thinobs run's alarms, dropping
# no frame. Half: whether the node keeps up at the bag's own rate is a
# timing, measured in docs/ROS.md rather than asserted (a 2-core machine's
# slow frame took it past two frames' time); alone all the same.
if(THINOBS_ROS_BUILT)
  set(ros_play_rate 0.5)
  thinobs_script_test(bag_export_then_import_gives_the_sequence_back ros/test_bag.sh
                      "bag round trip: .* same vision alarms; the EuRoC excerpt's bag .* runs as the excerpt" 600
                      $<TARGET_FILE:thinobs_cli> ${CMAKE_BINARY_DIR}/test-tmp/bag ${CMAKE_CURRENT_SOURCE_DIR}/data/euroc-v1-01-excerpt)
  thinobs_script_test(ros_node_on_a_played_bag_gives_the_runs_alarms ros/test_node.sh
                      "thinobs_ros: every frame at ${ros_play_rate} x the bag's rate, 0 dropped" 300
                      $<TARGET_FILE:thinobs_cli> ${CMAKE_BINARY_DIR}/ros ${CMAKE_BINARY_DIR}/test-tmp/ros-node ${ros_play_rate}
                      ${CMAKE_CURRENT_SOURCE_DIR}/data/euroc-v1-01-excerpt)
  set_tests_properties(ros_node_on_a_played_bag_gives_the_runs_alarms PROPERTIES RUN_SERIAL TRUE)
endif()

# A shared library links only what its build has in it (no libOpenCL without
# OpenCL, no OpenMP runtime without OpenMP).
if(BUILD_SHARED_LIBS)
  set(unwanted "")
  if(NOT THINOBS_OPENCL_BUILT)
    list(APPEND unwanted libOpenCL)
  endif()
  if(NOT THINOBS_OPENMP_BUILT)
    list(APPEND unwanted libgomp libomp)
  endif()
  if(unwanted)
    list(JOIN unwanted "|" unwanted_regex)
    add_test(NAME library_links_only_what_it_is_built_with COMMAND ldd $<TARGET_FILE:thinobs>)
    set_tests_properties(library_links_only_what_it_is_built_with PROPERTIES
      FAIL_REGULAR_EXPRESSION "${unwanted_regex}" PASS_REGULAR_EXPRESSION "libopencv_core")
  endif()
endif()
