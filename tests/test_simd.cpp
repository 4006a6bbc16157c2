// What is particular to the simd backend: its instruction set and its
// results whatever the number of threads. Its equivalence with the reference,
// stage by stage and end to end: test_backend_equivalence.cpp.
#include <gtest/gtest.h>
#include <omp.h>

#include "equivalence.hpp"
#include "simd/lanes.hpp"

using namespace thinobs;
using namespace thinobs::test;

TEST(Simd, ReportsItsInstructionSet) {
  std::cout << "simd backend: " << simd::instruction_set() << ", " << simd::kLanes << " int32 lanes\n";
  EXPECT_EQ(make_backend("simd")->name(), "simd");
}

TEST(Simd, StagesGiveTheSameWithAnyNumberOfThreads) {
  // Row bands per thread: more threads than rows leaves bands empty, and
  // hysteresis must cross every band border (8 threads on a 2-core machine too).
  const int cores = omp_get_max_threads();
  const auto ref = make_backend("ref"), simd = make_backend("simd");
  const std::vector<cv::Mat1b> images = test_images();
  for (const int threads : {1, 3, 8}) {
    omp_set_num_threads(threads);
    for (const cv::Mat1b& img : images)
      for (const EdgeParams& p : {EdgeParams{}, with_thresholds(2, 1), with_thresholds(30, 6)}) {
        EdgeMap a, b;
        ref->edges(img, edge_plan(p), a);
        simd->edges(img, edge_plan(p), b);
        expect_equal_maps(a, b, size_of(img) + " on " + std::to_string(threads) + " threads");
        DistanceField da, db;
        ref->distance(a, {}, da);
        simd->distance(a, {}, db);
        EXPECT_EQ(cv::countNonZero(da.nearest != db.nearest), 0) << size_of(img) << " on " << threads << " threads";
      }
  }
  omp_set_num_threads(cores);
}

