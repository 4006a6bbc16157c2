// What is particular to the simd backend: its instruction set and its
// results whatever the number of threads. Its equivalence with the reference,
// stage by stage and end to end: test_backend_equivalence.cpp.
#include <gtest/gtest.h>

#include "equivalence.hpp"
#include "simd/backend.hpp"
#include "simd/lanes.hpp"
#include "simd/search.hpp"
#include "stages/threads.hpp"

using namespace thinobs;
using namespace thinobs::test;

TEST(Simd, RunsTheWidestInstructionSetThisCpuHas) {
  const std::vector<std::string> sets = simd_instruction_sets();
  ASSERT_FALSE(sets.empty());
  EXPECT_EQ(sets.back(), "baseline") << "the baseline copy runs on every CPU of the target";
  const auto best = make_backend("simd");
  std::cout << "simd backend: " << best->device() << "\n";
  EXPECT_EQ(best->name(), "simd");
  EXPECT_EQ(best->device(), make_simd_backend(sets.front())->device());
  EXPECT_THROW(make_simd_backend("avx1024"), std::invalid_argument);
}

#ifdef _OPENMP

TEST(Simd, StagesGiveTheSameWithAnyNumberOfThreads) {
  // Row bands per thread: more threads than rows leaves bands empty, and
  // hysteresis must cross every band border (8 threads on a 2-core machine too).
  const int cores = max_threads();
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
#endif

TEST(Simd, ALongSegmentTakesNoMoreRoomThanTheImageHolds) {
  // A segment is walked step by step, but a line meets at most W + H pixels
  // of the image: the candidate buffers must not grow with its length (a
  // near-degenerate epipolar projection can be millions of pixels long).
  const cv::Mat1b img = random_image(64, 48, 7);
  EdgeMap map;
  make_backend("ref")->edges(img, edge_plan(with_thresholds(2, 1)), map);
  ASSERT_FALSE(map.edges.empty());
  SearchRequest q;
  q.origin_x = 3.2f, q.origin_y = 2.7f, q.dir_x = 0.8f, q.dir_y = 0.6f, q.t_min = 0, q.t_max = 1e7f;
  q.gx = map.edges[0].gx, q.gy = map.edges[0].gy;
  const std::vector<SearchRequest> requests(3, q);
  std::vector<SearchResult> ours, reference;
  simd::SearchWorkspace ws;
  simd::search(map, requests, {}, ours, ws);
  make_backend("ref")->search(map, requests, {}, reference);
  ASSERT_EQ(ours.size(), reference.size());
  for (std::size_t i = 0; i < ours.size(); ++i)
    EXPECT_TRUE(ours[i].count == reference[i].count && ours[i].mean_t == reference[i].mean_t &&
                ours[i].variance == reference[i].variance)
        << "request " << i;
  for (const auto& thread : ws.candidates)
    EXPECT_LE(thread.value.edge.size(), requests.size() * (64 + 48) + simd::kLanes);
}
