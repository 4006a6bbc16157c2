// The simd backend of each instruction set built in and the OpenCL backend
// against the reference, stage by stage and end to end (tests/equivalence.hpp
// says why the tolerance is none).
#include <algorithm>
#include <random>

#include "equivalence.hpp"
#include "simd/backend.hpp"

using namespace thinobs;
using namespace thinobs::test;

namespace {

// Every backend but the reference: each simd copy this CPU runs, and OpenCL
// when built in. Each is made by make_named_backend, never a fallback: an
// OpenCL test without OpenCL fails, saying why.
std::vector<std::string> tested_backends() {
  std::vector<std::string> names = backends_here();
  names.erase(std::remove(names.begin(), names.end(), std::string("ref")), names.end());
  return names;
}

class Equivalence : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    ref_ = make_backend("ref");
    ASSERT_NO_THROW(tested_ = make_named_backend(GetParam()));
    std::cout << GetParam() << " on " << tested_->device() << "\n";
  }
  std::unique_ptr<Backend> ref_, tested_;
};

TEST_P(Equivalence, EdgesEqualTheReference) {
  int total = 0;
  for (const cv::Mat1b& img : test_images())
    for (const EdgeParams& p : {EdgeParams{}, with_thresholds(2, 1), with_thresholds(30, 6), with_thresholds(8, 8)}) {
      EdgeMap a, b;
      ref_->edges(img, edge_plan(p), a);
      tested_->edges(img, edge_plan(p), b);
      expect_equal_maps(a, b, size_of(img) + " thresholds " + std::to_string(p.high_threshold));
      total += static_cast<int>(a.edges.size());
      // Hysteresis kept weak edges (low < high), so linking was exercised.
      if (p.low_threshold < p.high_threshold && img.total() > 10000) {
        EXPECT_GT(static_cast<int>(a.edges.size()), a.strong);
      }
    }
  EXPECT_GT(total, 100000);
}

TEST_P(Equivalence, EdgesUnderABoostFloorEqualTheReference) {
  int fewer = 0;
  for (const cv::Mat1b& img : test_images()) {
    EdgeMap a, b, unfloored;
    ref_->edges(img, edge_plan(with_boost_floor(with_thresholds(4, 2), 1.5)), a);
    tested_->edges(img, edge_plan(with_boost_floor(with_thresholds(4, 2), 1.5)), b);
    expect_equal_maps(a, b, size_of(img) + " boost floor 1.5");
    ref_->edges(img, edge_plan(with_thresholds(4, 2)), unfloored);
    fewer += a.edges.size() < unfloored.edges.size();
  }
  EXPECT_GT(fewer, 0) << "the floor kept some crossing from its boost";
}

TEST_P(Equivalence, ReusedBuffersGiveTheSameEdgesWhenTheSizeChanges) {
  for (const cv::Mat1b& img : {random_image(640, 480, 7), random_image(31, 9, 8), random_image(640, 480, 9)}) {
    EdgeMap a, b;
    ref_->edges(img, edge_plan({}), a);
    tested_->edges(img, edge_plan({}), b);
    expect_equal_maps(a, b, size_of(img));
  }
}

TEST_P(Equivalence, EdgesOfAViewIntoALargerImageEqualTheReference) {
  const cv::Mat1b whole = random_image(200, 120, 12);
  const cv::Mat1b view = whole(cv::Rect(13, 7, 150, 100));  // rows not contiguous
  EdgeMap a, b;
  ref_->edges(view, edge_plan({}), a);
  tested_->edges(view, edge_plan({}), b);
  expect_equal_maps(a, b, "a 150x100 view");
}

TEST_P(Equivalence, DistanceEqualsTheReference) {
  for (const cv::Mat1b& img : test_images())
    for (const EdgeParams& p : {EdgeParams{}, with_thresholds(60, 30)}) {  // dense and sparse maps
      EdgeMap e;
      ref_->edges(img, edge_plan(p), e);
      for (const int radius : {0, 1, 3, 10, 25, 4000}) {  // 4000: the whole image, an unbounded transform
        if (radius > 25 && img.total() > 100000) continue;  // the reference's window is O(width) a pixel there
        DistanceField a, b;
        ref_->distance(e, {radius}, a);
        tested_->distance(e, {radius}, b);
        EXPECT_EQ(cv::countNonZero(a.squared != b.squared), 0) << size_of(img) << " radius " << radius;
        EXPECT_EQ(cv::countNonZero(a.nearest != b.nearest), 0) << size_of(img) << " radius " << radius;
      }
    }
  // No edge at all: every distance "none".
  EdgeMap empty;
  ref_->edges(cv::Mat1b(9, 13, uchar(40)), edge_plan({}), empty);
  DistanceField d;
  tested_->distance(empty, {}, d);
  EXPECT_EQ(cv::countNonZero(d.nearest != -1), 0);
}

TEST_P(Equivalence, SearchEqualsTheReference) {
  std::mt19937 rng(11);
  for (const cv::Mat1b& img : test_images()) {
    EdgeMap target;
    ref_->edges(img, edge_plan({}), target);
    if (target.edges.empty()) continue;
    const std::vector<SearchRequest> requests = random_requests(target, 3000, rng);
    for (const SearchParams& params : search_settings()) {
      std::vector<SearchResult> a;
      expect_same_search(*ref_, *tested_, target, requests, size_of(img) + " band " + std::to_string(params.row_band), a,
                         params);
      int with_candidates = 0;
      for (const SearchResult& r : a) with_candidates += r.count > 0;
      if (img.total() > 10000) {
        EXPECT_GT(with_candidates, 300) << size_of(img);
      }
    }
  }
  // No request: nothing to do, nothing returned.
  std::vector<SearchResult> none(3);
  EdgeMap target;
  ref_->edges(random_image(20, 10, 3), edge_plan({}), target);
  tested_->search(target, {}, {}, none);
  EXPECT_TRUE(none.empty());
}

// A map made by hand need not list its edges in raster order: the index map
// still says where each one is (simd finds an edge by its rank in raster order
// only when the list is in that order).
TEST_P(Equivalence, SearchOfAMapListedOutOfOrderEqualsTheReference) {
  std::mt19937 rng(12);
  EdgeMap target;
  ref_->edges(test_images().back(), edge_plan({}), target);
  ASSERT_GT(target.edges.size(), 100u);
  std::shuffle(target.edges.begin(), target.edges.end(), rng);
  for (std::size_t i = 0; i < target.edges.size(); ++i) target.index(target.edges[i].y, target.edges[i].x) = static_cast<int>(i);
  target.device_tag = 0;
  std::vector<SearchResult> a;
  const std::vector<SearchRequest> requests = random_requests(target, 3000, rng);
  expect_same_search(*ref_, *tested_, target, requests, "shuffled edge list, banded", a, search_settings()[1]);
  expect_same_search(*ref_, *tested_, target, requests, "shuffled edge list", a);
  int with_candidates = 0;
  for (const SearchResult& r : a) with_candidates += r.count > 0;
  EXPECT_GT(with_candidates, 300);
}

// The detector makes its backend by name: "simd" is the widest copy this CPU runs.
TEST_P(Equivalence, WholeDetectorEqualsTheReferenceOnGeneratedSequences) {
  if (GetParam().rfind("simd:", 0) == 0 && GetParam() != "simd:" + simd_instruction_sets().front())
    GTEST_SKIP() << "the detector runs the widest copy, simd:" << simd_instruction_sets().front();
  const std::string backend = GetParam() == "opencl" ? "opencl" : "simd";
  expect_same_runs(backend, generated("pole", 30), "pole", Mode::stereo);
  expect_same_runs(backend, generated("cable", 30), "cable", Mode::stereo);
  expect_same_runs(backend, generated("cable", 30), "cable_mono", Mode::mono);
}

INSTANTIATE_TEST_SUITE_P(Backends, Equivalence, ::testing::ValuesIn(tested_backends()), [](const auto& param_info) {
  std::string name = param_info.param;
  std::replace(name.begin(), name.end(), ':', '_');
  return name;
});

}  // namespace
