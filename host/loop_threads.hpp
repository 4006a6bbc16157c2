#pragma once
// Where the host's loops over edges run: the detector's glue (requests,
// filter updates, landings) and the tracker's sums. Each item is computed on
// its own and written to its own place, so the results do not depend on the
// threads or their number.
namespace thinobs {

enum class LoopThreads {
  caller,  // the calling thread alone
  openmp,  // OpenMP's team (the calling thread alone in a build without OpenMP)
  // OpenCV's pool (TBB in Debian's OpenCV), whose idle workers soon sleep:
  // beside a backend with threads of its own on the host's cores (PoCL's CPU
  // device). OpenMP's idle workers spin, and against PoCL's threads that
  // costs more than the loops gain (docs/OPENCL.md).
  opencv,
};

// body(begin, end) over [0, n), each range non-empty: in pieces of `grain`
// items taken in turn by the threads (for items of uneven cost), or with
// grain 0 in one even share a thread; the caller alone takes [0, n) at
// once. The body is called through a pointer: a std::function would
// allocate at every loop.
using RangeCall = void (*)(const void* body, int begin, int end);
void for_each_range(LoopThreads threads, int n, int grain, RangeCall call, const void* body);
template <class Body>
void for_each_range(LoopThreads threads, int n, int grain, const Body& body) {
  for_each_range(
      threads, n, grain, [](const void* b, int begin, int end) { (*static_cast<const Body*>(b))(begin, end); }, &body);
}

}  // namespace thinobs
