// The kernels built as for a device that rounds division and square root
// off the correct result and flushes denormals (stages/formulas.h's
// ROUNDING_ULPS, set by $THINOBS_OPENCL_ROUNDING_ULPS): such a device does
// not report correct rounding, so the kernels divide and take roots in
// integers (SOFT_DIVIDE_SQRT) and still give ref/'s bits, stage by stage and
// through the whole detector. Run by the CTest entry opencl_rounded_off_3_ulps;
// skipped without the variable.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "equivalence.hpp"
#include "kernels/backend.hpp"
#include "kernels/program.hpp"

using namespace thinobs;
using namespace thinobs::test;

namespace {

constexpr opencl::KernelShape kShapes[] = {opencl::KernelShape::cpu, opencl::KernelShape::gpu};

class OpenClRoundedOff : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* asked = std::getenv(kRoundingVariable);
    if (!asked || std::atoi(asked) <= 0) GTEST_SKIP() << kRoundingVariable << " is not set: the device's own rounding";
    for (const auto shape : kShapes) {
      const std::string& options = opencl::program_for(opencl::choose_device(""), shape).options;
      ASSERT_NE(options.find(std::string("-DROUNDING_ULPS=") + asked), std::string::npos) << options;
      ASSERT_NE(options.find("-DSOFT_DIVIDE_SQRT=1"), std::string::npos) << options;
    }
  }
};

}  // namespace

TEST_F(OpenClRoundedOff, EveryStageEqualsTheReference) {
  const auto ref = make_backend("ref");
  for (const auto shape : kShapes) {
    const auto cl = make_opencl_backend("", shape);
    std::mt19937 rng(11);
    for (const cv::Mat1b& img : test_images()) {
      const std::string what = size_of(img) + (shape == opencl::KernelShape::gpu ? ", gpu shape" : ", cpu shape");
      EdgeMap a, b;
      ref->edges(img, edge_plan(with_thresholds(8, 4)), a);
      cl->edges(img, edge_plan(with_thresholds(8, 4)), b);
      expect_equal_maps(a, b, what);
      if (a.edges.empty()) continue;
      const std::vector<SearchRequest> requests = random_requests(a, 2000, rng);
      std::vector<SearchResult> results;
      for (const SearchParams& params : search_settings())
        expect_same_search(*ref, *cl, b, requests, what + ", band " + std::to_string(params.row_band), results, params);
    }
  }
}

TEST_F(OpenClRoundedOff, TheDetectorEqualsTheReference) {
  expect_same_runs("opencl", generated("pole", 30), "pole", Mode::stereo);
  expect_same_runs("opencl", generated("cable", 30), "cable", Mode::stereo);
  expect_same_runs("opencl", generated("cable", 30), "cable_mono", Mode::mono);
}
