// No allocation per frame on the hot path once the first frames are done
// (issues 4 and 5): counted by replacing the global operator new in this binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <opencv2/imgcodecs.hpp>

#include "fixtures.hpp"
#include "host/build_config.hpp"
#include "host/pipeline/detector.hpp"
#include "kernels/backend.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace thinobs;
namespace fs = std::filesystem;

namespace {

std::vector<cv::Mat1b> frames(const fs::path& seq, const std::string& cam, int n) {
  std::vector<fs::path> files;
  for (const auto& f : fs::directory_iterator(seq / "mav0" / cam / "data")) files.push_back(f.path());
  std::sort(files.begin(), files.end());
  std::vector<cv::Mat1b> out;
  for (int i = 0; i < n && i < static_cast<int>(files.size()); ++i) out.push_back(cv::imread(files[i].string(), cv::IMREAD_GRAYSCALE));
  return out;
}

}  // namespace

// The stages of one backend over three frames, twice.
void expect_stages_allocate_nothing_once_warm(Backend& backend) {
  const fs::path seq = test::generated("pole", 4, 640, 480);
  const auto left = frames(seq, "cam0", 3);
  ASSERT_EQ(left.size(), 3u);
  Backend* const simd = &backend;
  EdgeMap maps[3];  // one per frame, as the detector keeps its past frames' maps
  DistanceField field;
  std::vector<SearchRequest> requests;
  std::vector<SearchResult> results;
  const EdgePlan plan = edge_plan({});
  // Two passes over three frames: the first grows the buffers to what the
  // frames need (capacity grows by doubling: a new, larger frame may still
  // allocate), the second must not allocate at all.
  long counted[3] = {0, 0, 0};
  for (int i = 0; i < 6; ++i) {
    EdgeMap& m = maps[i % 3];
    const long before_edges = allocations.load();
    simd->edges(left[i % 3], plan, m);
    const long before_distance = allocations.load();
    simd->distance(m, DistanceParams{}, field);
    requests.assign(m.edges.size(), SearchRequest{});  // outside the counted calls
    for (std::size_t k = 0; k < m.edges.size(); ++k) {
      SearchRequest& q = requests[k];
      q.origin_x = m.edges[k].sx, q.origin_y = m.edges[k].sy, q.dir_x = -1, q.t_max = 64, q.gx = m.edges[k].gx, q.gy = m.edges[k].gy;
    }
    results.reserve(requests.size() + 16);
    const long before_search = allocations.load();
    simd->search(m, requests, {}, results);
    const long after = allocations.load();
    if (i >= 3) counted[0] += before_distance - before_edges, counted[1] += before_search - before_distance, counted[2] += after - before_search;
  }
  EXPECT_EQ(counted[0], 0) << backend.name() << " edges";
  EXPECT_EQ(counted[1], 0) << backend.name() << " distance";
  EXPECT_EQ(counted[2], 0) << backend.name() << " search";
}

TEST(Allocations, SimdStagesAllocateNothingOnceWarm) { expect_stages_allocate_nothing_once_warm(*make_backend("simd")); }

// The host glue's allocations (the OpenCL driver's own, through malloc, are not counted).
#if THINOBS_WITH_OPENCL
TEST(Allocations, OpenClStagesAllocateNothingOnceWarm) {
  expect_stages_allocate_nothing_once_warm(*make_opencl_backend(""));
}
#endif

TEST(Allocations, DetectorAllocatesAlmostNothingPerFrameOnceWarm) {
  const fs::path seq = test::generated("pole", 12, 640, 480);
  const auto left = frames(seq, "cam0", 12), right = frames(seq, "cam1", 12);
  ASSERT_EQ(left.size(), 12u);
  const RectifiedGeometry g = test::vga_geometry();
  Detector det(DetectorConfig{}, g);
  FrameResult r;
  long warm = 0;
  std::size_t edges = 0;
  for (int i = 0; i < 12; ++i) {
    StereoInput in;
    in.t = (i + 1) * 50'000'000LL;
    in.left = left[i], in.right = right[i];
    const long before = allocations.load();
    det.process(in, r);
    if (i >= 6) warm += allocations.load() - before, edges += r.edges.size();
  }
  // What is left: the labelling's component filter (OpenCV's connected
  // components) and OpenMP's; none scales with the edges. Each frame here
  // has thousands of edges.
  std::cout << "allocations per warm frame: " << warm / 6.0 << " (" << edges / 6 << " edges a frame)\n";
  EXPECT_LT(warm / 6.0, 10.0);  // 8 here: a regression guard, not a target
}
