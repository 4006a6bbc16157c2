find_package(benchmark REQUIRED)
add_executable(thinobs_bench bench_main.cpp bench_detector.cpp bench_stages.cpp bench_tools.cpp frames.cpp timeline.cpp)
target_link_libraries(thinobs_bench PRIVATE thinobs_tools benchmark::benchmark)
thinobs_warnings(thinobs_bench)
