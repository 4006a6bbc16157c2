#include "host/loop_threads.hpp"

#include <algorithm>
#include <cstdint>
#include <opencv2/core/utility.hpp>

#include "stages/threads.hpp"

namespace thinobs {

namespace {

// The pieces of a loop as OpenCV's parallel_for_ takes them (a body object of
// its own kind: its std::function overload would allocate).
class Pieces : public cv::ParallelLoopBody {
 public:
  Pieces(int n, int grain, int pieces, RangeCall call, const void* body)
      : n_(n), grain_(grain), pieces_(pieces), call_(call), body_(body) {}
  void operator()(const cv::Range& r) const override {
    for (int k = r.start; k < r.end; ++k) {
      if (grain_ > 0)
        call_(body_, k * grain_, std::min(n_, (k + 1) * grain_));
      else
        call_(body_, static_cast<int>(std::int64_t{n_} * k / pieces_),
              static_cast<int>(std::int64_t{n_} * (k + 1) / pieces_));
    }
  }

 private:
  int n_, grain_, pieces_;
  RangeCall call_;
  const void* body_;
};

}  // namespace

void for_each_range(LoopThreads threads, int n, int grain, RangeCall call, const void* body) {
  if (n <= 0) return;
  if (threads == LoopThreads::caller || n == 1) {
    call(body, 0, n);
    return;
  }
  if (threads == LoopThreads::opencv) {
    const int pieces = grain > 0 ? (n + grain - 1) / grain : std::min(n, std::max(1, cv::getNumThreads()));
    cv::parallel_for_(cv::Range(0, pieces), Pieces(n, grain, pieces, call, body), pieces);
    return;
  }
  if (grain > 0) {
    const int pieces = (n + grain - 1) / grain;
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = 0; k < pieces; ++k) call(body, k * grain, std::min(n, (k + 1) * grain));
    return;
  }
#pragma omp parallel
  {
    const std::int64_t t = thread_number(), T = team_size();
    const int begin = static_cast<int>(n * t / T), end = static_cast<int>(n * (t + 1) / T);
    if (begin < end) call(body, begin, end);  // more threads than items: some get none
  }
}

}  // namespace thinobs
