// Every kernel of every shape against the reference on images of a few
// thousand pixels: small enough to run on oclgrind, which checks each access
// and barrier (tests/oclgrind/check.sh, CTest label `oclgrind`); on PoCL
// they run with the rest of the suite. Under oclgrind the work-group of the
// gpu shape is $THINOBS_OPENCL_WORK_GROUP, which the tests check they got.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <random>

#include "equivalence.hpp"
#include "kernels/backend.hpp"
#include "kernels/program.hpp"

using namespace thinobs;
using namespace thinobs::test;

namespace {

constexpr opencl::KernelShape kShapes[] = {opencl::KernelShape::gpu, opencl::KernelShape::cpu,
                                           opencl::KernelShape::cpu_narrow};

std::string name_of(opencl::KernelShape s) {
  return s == opencl::KernelShape::gpu ? "gpu shape" : s == opencl::KernelShape::cpu ? "cpu shape" : "narrow cpu shape";
}

// A faint spiral, bright at its outer end only, so that linking runs its
// length across tiles and back: both rows and both columns of the cpu shape's 256x64 tiles, most of the gpu shape's 19 x 9.
cv::Mat1b spiral_image(int w, int h) {
  cv::Mat1b img(h, w, uchar(100));
  std::vector<cv::Point> spiral;
  for (double a = 0; a < 3 * 2 * CV_PI; a += 0.01) {
    const double turns = a / (2 * CV_PI);
    spiral.emplace_back(w / 2 + static_cast<int>((3 + w / 7.0 * turns) * std::cos(a)),
                        h / 2 + static_cast<int>((3 + h / 6.0 * turns) * std::sin(a)));
  }
  const std::size_t bright = spiral.size() * 19 / 20;
  cv::polylines(img, std::vector<cv::Point>(spiral.begin(), spiral.begin() + bright + 1), false, cv::Scalar(130), 1);
  cv::polylines(img, std::vector<cv::Point>(spiral.begin() + bright, spiral.end()), false, cv::Scalar(250), 1);
  return img;
}

std::vector<cv::Mat1b> small_images() {
  return {random_image(1, 1, 1), random_image(7, 3, 2), random_image(61, 37, 3), random_image(33, 70, 4),
          spiral_image(300, 72)};
}

std::vector<EdgeParams> edge_settings() {
  return {EdgeParams{}, with_thresholds(30, 2), with_boost_floor(with_thresholds(4, 2), 1.0)};
}

// One image and edge setting on one backend: edges, the distance transform
// of the map it kept and searches into it, all equal to ref's.
void expect_equal_stages(Backend& ref, Backend& cl, const cv::Mat1b& img, const EdgeParams& p,
                         const std::string& what, std::mt19937& rng) {
  EdgeMap a, b;
  ref.edges(img, edge_plan(p), a);
  cl.edges(img, edge_plan(p), b);
  expect_equal_maps(a, b, what);
  DistanceField da, db;
  ref.distance(a, {}, da);
  cl.distance(b, {}, db);  // the map kept on the device
  EXPECT_EQ(cv::countNonZero(da.squared != db.squared), 0) << what;
  EXPECT_EQ(cv::countNonZero(da.nearest != db.nearest), 0) << what;
  if (a.edges.empty()) return;
  std::vector<SearchResult> results;
  const std::vector<SearchRequest> requests = random_requests(a, 60, rng);
  std::vector<SearchParams> searches = search_settings();  // the most listed places first: that buffer never grows
  std::sort(searches.begin(), searches.end(),
            [](const SearchParams& l, const SearchParams& r) { return l.max_listed > r.max_listed; });
  for (const SearchParams& params : searches)
    expect_same_search(ref, cl, b, requests, what + " band " + std::to_string(params.row_band), results, params);
}

}  // namespace

TEST(OpenClOnSmallImages, TheWorkGroupsAreWhatTheEnvironmentAsks) {
  const char* asked = std::getenv(kWorkGroupVariable);
  if (!asked) GTEST_SKIP() << kWorkGroupVariable << " is not set: the device's own work-groups";
  const std::size_t group = std::strtoul(asked, nullptr, 10);
  const opencl::Program& p = opencl::program_for(opencl::choose_device(""), opencl::KernelShape::gpu);
  std::cout << "device: " << p.device.platform_name << " / " << p.device.name << "\n";
  EXPECT_EQ(p.local_x * p.local_y, group) << p.local_x << " x " << p.local_y;
  EXPECT_EQ(static_cast<std::size_t>(p.tile_w * p.tile_h), group) << p.tile_w << " x " << p.tile_h;
  EXPECT_EQ(p.local_walk, std::min<std::size_t>(group, 64));
}

TEST(OpenClOnSmallImages, EveryShapeEqualsTheReference) {
  // A backend a shape, through images of every size: its buffers grow.
  const auto ref = make_backend("ref");
  for (const auto shape : kShapes) {
    const auto cl = make_opencl_backend("", shape);
    std::mt19937 rng(7);
    for (const cv::Mat1b& img : small_images())
      for (const EdgeParams& p : edge_settings()) expect_equal_stages(*ref, *cl, img, p, size_of(img) + ", " + name_of(shape), rng);
  }
}

TEST(OpenClOnSmallImages, EveryShapeEqualsTheReferenceWithBuffersMadeForIt) {
  // A backend for each image and setting, all kept to the end: every buffer
  // is made once, for the work it holds, and none is released. What
  // oclgrind's uninitialised-value check needs (tests/oclgrind/README.md).
  const auto ref = make_backend("ref");
  std::vector<std::unique_ptr<Backend>> kept;
  for (const auto shape : kShapes) {
    std::mt19937 rng(7);
    for (const cv::Mat1b& img : small_images())
      for (const EdgeParams& p : edge_settings()) {
        kept.push_back(make_opencl_backend("", shape));
        expect_equal_stages(*ref, *kept.back(), img, p, size_of(img) + ", " + name_of(shape), rng);
      }
  }
}

TEST(OpenClOnSmallImages, TheSpiralIsLinkedAcrossTilesFromItsStrongEnd) {
  // What makes small_images' spiral the linking test: with the thresholds
  // of edge_settings' second setting its weak turns are edges only through
  // hysteresis from the strong end, across the shapes' tiles. The shapes'
  // maps of it equal ref's in the tests above.
  EdgeMap a;
  make_backend("ref")->edges(spiral_image(300, 72), edge_plan(with_thresholds(30, 2)), a);
  EXPECT_GT(static_cast<int>(a.edges.size()), 10 * a.strong) << a.strong << " strong, " << a.edges.size() << " in all";
  int in_row[2] = {}, in_column[2] = {};  // edges in each row and column of the cpu shape's 256x64 tiles
  for (const EdgePixel& e : a.edges) ++in_row[e.y >= 64], ++in_column[e.x >= 256];
  for (int k : {0, 1}) {
    EXPECT_GT(in_row[k], 0) << "no edge in the cpu shape's tile row " << k;
    EXPECT_GT(in_column[k], 0) << "no edge in the cpu shape's tile column " << k;
  }
}
