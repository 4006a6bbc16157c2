// The host loops' threads (host/loop_threads.hpp): every item once, whatever
// runs them (the tracker's test checks its results on each).
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "host/loop_threads.hpp"

using namespace thinobs;

namespace {

const LoopThreads kEvery[] = {LoopThreads::caller, LoopThreads::openmp, LoopThreads::opencv};

}  // namespace

TEST(LoopThreads, EveryItemIsVisitedOnceInRangesThatDoNotOverlap) {
  for (LoopThreads where : kEvery)
    for (int n : {0, 1, 2, 3, 17, 1000, 4099})
      for (int grain : {0, 1, 7, 256}) {
        std::vector<std::atomic<int>> visits(static_cast<std::size_t>(n));
        std::atomic<int> bad_ranges{0};
        for_each_range(where, n, grain, [&](int begin, int end) {
          const bool whole = where == LoopThreads::caller && begin == 0 && end == n;
          if (begin < 0 || end > n || begin >= end || (grain > 0 && end - begin > grain && !whole)) ++bad_ranges;
          for (int i = begin; i < end; ++i) ++visits[static_cast<std::size_t>(i)];
        });
        EXPECT_EQ(bad_ranges.load(), 0) << int(where) << " n " << n << " grain " << grain;
        int wrong = 0;
        for (const auto& v : visits) wrong += v.load() != 1;
        EXPECT_EQ(wrong, 0) << int(where) << " n " << n << " grain " << grain;
      }
}
