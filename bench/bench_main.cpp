// thinobs_bench: the whole detector (bench_detector.cpp), each data-parallel
// stage on each backend (bench_stages.cpp) and the tools (bench_tools.cpp),
// all with real time. docs/PERFORMANCE.md gives the runs and their numbers.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
