# libFuzzer targets of the readers (THINOBS_FUZZ, clang). Each runs for a
# fixed time as a test labelled `fuzz`, from its seed corpus in corpus/NAME
# (read only) and a working corpus in the build tree that it grows; an input
# that fails is kept in the build tree's fuzz-findings/.
set(THINOBS_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz test runs")
foreach(name csv sensor_yaml pfm config)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE thinobs_tools)  # the PFM reader is a tool's
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  thinobs_warnings(fuzz_${name})
  set(work ${CMAKE_BINARY_DIR}/fuzz-corpus/${name})
  file(MAKE_DIRECTORY ${work} ${CMAKE_BINARY_DIR}/fuzz-findings)
  add_test(NAME fuzz_${name}
    COMMAND fuzz_${name} -max_total_time=${THINOBS_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
            -artifact_prefix=${CMAKE_BINARY_DIR}/fuzz-findings/${name}-
            ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz
    ENVIRONMENT "TMPDIR=${CMAKE_BINARY_DIR}/test-tmp;ASAN_OPTIONS=detect_leaks=1")
endforeach()
