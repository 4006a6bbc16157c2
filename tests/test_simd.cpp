// The simd backend against the reference, stage by stage and end to end.
//
// Tolerance: none. Every decision is integer (blur, DoG, gradient,
// thresholds, hysteresis, distances) and every real value (subpixel
// crossings, gradients in grey levels, candidate positions and their mean and
// variance) is computed by the same expressions in the same order without
// fused multiply-adds (-ffp-contract=off), so the outputs are equal bit for
// bit; a test that needed a tolerance would be hiding a difference in steps.
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "fixtures.hpp"
#include "host/backend.hpp"
#include "host/io/csv.hpp"
#include "host/io/pfm.hpp"
#include "simd/lanes.hpp"
#include "tools/run.hpp"

using namespace thinobs;
namespace fs = std::filesystem;

namespace {

// Noise smoothed at a few scales: edges of every orientation, curvature and strength.
cv::Mat1b random_image(int w, int h, unsigned seed) {
  cv::Mat1f sum(h, w, 0.0f);
  cv::RNG rng(seed);
  for (const double sigma : {0.0, 1.5, 4.0}) {
    cv::Mat1f n(h, w);
    rng.fill(n, cv::RNG::UNIFORM, 0.0, 255.0);
    if (sigma > 0) cv::GaussianBlur(n, n, cv::Size(), sigma);
    sum += n / 3.0f;
  }
  cv::Mat1b out;
  cv::normalize(sum, sum, 0, 255, cv::NORM_MINMAX);
  sum.convertTo(out, CV_8U);
  return out;
}

std::vector<cv::Mat1b> test_images() {
  std::vector<cv::Mat1b> images = {random_image(1, 1, 1), random_image(7, 3, 2), random_image(641, 479, 3),
                                   random_image(17, 33, 4), random_image(320, 240, 5)};
  const fs::path frames = test::generated("pole", 2) / "mav0" / "cam0" / "data";
  for (const auto& f : fs::directory_iterator(frames)) {
    images.push_back(cv::imread(f.path().string(), cv::IMREAD_GRAYSCALE));
    break;
  }
  images.push_back(cv::imread((test::data_dir() / "middlebury-aloe" / "aloeL.jpg").string(), cv::IMREAD_GRAYSCALE));
  for (const auto& m : images) EXPECT_FALSE(m.empty());
  return images;
}

std::string size_of(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

void expect_equal_maps(const EdgeMap& a, const EdgeMap& b, const std::string& what) {
  ASSERT_EQ(a.edges.size(), b.edges.size()) << what;
  EXPECT_EQ(a.strong, b.strong) << what;
  EXPECT_EQ(cv::countNonZero(a.mask != b.mask), 0) << what << ": edge maps differ";
  EXPECT_EQ(cv::countNonZero(a.index != b.index), 0) << what << ": edge indices differ";
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    const EdgePixel &p = a.edges[i], &q = b.edges[i];
    ASSERT_TRUE(p.x == q.x && p.y == q.y && p.sx == q.sx && p.sy == q.sy && p.gx == q.gx && p.gy == q.gy &&
                p.magnitude == q.magnitude)
        << what << ": edge " << i << " at (" << p.x << ", " << p.y << ")";
  }
}

EdgeParams with_thresholds(double high, double low) {
  EdgeParams p;
  p.high_threshold = high, p.low_threshold = low;
  return p;
}

}  // namespace

TEST(Simd, ReportsItsInstructionSet) {
  std::cout << "simd backend: " << simd::instruction_set() << ", " << simd::kLanes << " int32 lanes\n";
  EXPECT_EQ(make_backend("simd")->name(), "simd");
}

TEST(Simd, EdgesEqualTheReference) {
  const auto ref = make_backend("ref"), simd = make_backend("simd");
  int total = 0;
  for (const cv::Mat1b& img : test_images())
    for (const EdgeParams& p : {EdgeParams{}, with_thresholds(2, 1), with_thresholds(30, 6), with_thresholds(8, 8)}) {
      EdgeMap a, b;
      ref->edges(img, edge_plan(p), a);
      simd->edges(img, edge_plan(p), b);
      expect_equal_maps(a, b, size_of(img) + " thresholds " + std::to_string(p.high_threshold));
      total += static_cast<int>(a.edges.size());
      // Hysteresis kept weak edges (low < high), so linking was exercised.
      if (p.low_threshold < p.high_threshold && img.total() > 10000) {
        EXPECT_GT(static_cast<int>(a.edges.size()), a.strong);
      }
    }
  EXPECT_GT(total, 100000);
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

TEST(Simd, ReusedBuffersGiveTheSameEdgesWhenTheSizeChanges) {
  const auto ref = make_backend("ref"), simd = make_backend("simd");
  for (const cv::Mat1b& img : {random_image(640, 480, 7), random_image(31, 9, 8), random_image(640, 480, 9)}) {
    EdgeMap a, b;
    ref->edges(img, edge_plan({}), a);
    simd->edges(img, edge_plan({}), b);
    expect_equal_maps(a, b, size_of(img));
  }
}

TEST(Simd, DistanceEqualsTheReference) {
  const auto ref = make_backend("ref"), simd = make_backend("simd");
  for (const cv::Mat1b& img : test_images())
    for (const EdgeParams& p : {EdgeParams{}, with_thresholds(60, 30)}) {  // dense and sparse maps
      EdgeMap e;
      ref->edges(img, edge_plan(p), e);
      for (const int radius : {0, 1, 3, 10, 25, 4000}) {  // 4000: the whole image, an unbounded transform
        if (radius > 25 && img.total() > 100000) continue;  // the reference's window is O(width) a pixel there
        DistanceField a, b;
        ref->distance(e, {radius}, a);
        simd->distance(e, {radius}, b);
        EXPECT_EQ(cv::countNonZero(a.squared != b.squared), 0) << size_of(img) << " radius " << radius;
        EXPECT_EQ(cv::countNonZero(a.nearest != b.nearest), 0) << size_of(img) << " radius " << radius;
      }
    }
  // No edge at all: every distance "none".
  EdgeMap empty;
  ref->edges(cv::Mat1b(9, 13, uchar(40)), edge_plan({}), empty);
  DistanceField d;
  simd->distance(empty, {}, d);
  EXPECT_EQ(cv::countNonZero(d.nearest != -1), 0);
}

TEST(Simd, SearchEqualsTheReference) {
  const auto ref = make_backend("ref"), simd = make_backend("simd");
  std::mt19937 rng(11);
  for (const cv::Mat1b& img : test_images()) {
    EdgeMap target;
    ref->edges(img, edge_plan({}), target);
    if (target.edges.empty()) continue;
    // Requests from the target's own edges, moved and turned a little, along
    // rows (stereo) and at every angle (epipolar), some partly off the image.
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<SearchRequest> requests;
    for (int k = 0; k < 3000; ++k) {
      const EdgePixel& e = target.edges[rng() % target.edges.size()];
      SearchRequest q;
      const float angle = k % 2 ? 3.14159265f : 3.14159265f * u(rng);
      q.dir_x = std::cos(angle), q.dir_y = std::sin(angle);
      q.origin_x = e.sx + 6 * u(rng), q.origin_y = e.sy + 6 * u(rng);
      q.t_min = k % 5 == 0 ? 0.0f : 20 * u(rng);
      q.t_max = q.t_min + (k % 7 == 0 ? 70.0f : 12 * (u(rng) + 1));
      q.gx = e.gx * (1 + 0.4f * u(rng)), q.gy = e.gy * (1 + 0.4f * u(rng));
      requests.push_back(q);
    }
    requests.push_back(SearchRequest{});  // empty segment
    SearchRequest reversed;
    reversed.t_min = 5, reversed.t_max = 2;
    requests.push_back(reversed);
    std::vector<SearchResult> a, b;
    ref->search(target, requests, {}, a);
    simd->search(target, requests, {}, b);
    ASSERT_EQ(a.size(), b.size());
    int with_candidates = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(a[i].count == b[i].count && a[i].mean_t == b[i].mean_t && a[i].variance == b[i].variance)
          << size_of(img) << " request " << i << ": " << a[i].count << " / " << b[i].count << " candidates";
      with_candidates += a[i].count > 0;
    }
    if (img.total() > 10000) {
      EXPECT_GT(with_candidates, 300) << size_of(img);
    }
  }
}

// The whole detector, frame by frame: the same alarms and the same disparities.
void expect_same_runs(const fs::path& seq_dir, const std::string& name, Mode mode) {
  const Sequence seq = Sequence::open(seq_dir);
  std::vector<fs::path> outs;
  for (const std::string backend : {"ref", "simd"}) {
    cli::RunOptions o;
    o.config.backend = backend;
    o.config.mode = mode;
    outs.push_back(test::scratch("simd_vs_ref_" + name + "_" + backend));
    ASSERT_EQ(cli::run_detector(seq, outs.back(), o), static_cast<int>(seq.frame_count()));
  }
  const auto a = csv::read_result_frames(outs[0] / "frames.csv", stderr_reporter());
  const auto b = csv::read_result_frames(outs[1] / "frames.csv", stderr_reporter());
  ASSERT_EQ(a.size(), b.size());
  int alarms = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].alarm, b[i].alarm) << name << " frame " << i;
    EXPECT_EQ(a[i].n_obstacle_edges, b[i].n_obstacle_edges) << name << " frame " << i;
    alarms += a[i].alarm;
  }
  int compared = 0;
  for (const auto& f : fs::directory_iterator(outs[0] / "disparity")) {
    const cv::Mat1f da = pfm::read(f.path()), db = pfm::read(outs[1] / "disparity" / f.path().filename());
    ASSERT_EQ(da.size(), db.size());
    // NaN where no edge: compare the bit patterns' meaning, NaN equal to NaN.
    const cv::Mat1b differ = (da != db) & ((da == da) | (db == db));
    EXPECT_EQ(cv::countNonZero(differ), 0) << name << " " << f.path().filename();
    ++compared;
  }
  EXPECT_EQ(compared, static_cast<int>(a.size()));
  std::cout << name << ": " << a.size() << " frames, " << alarms << " with an alarm, identical\n";
}

TEST(Simd, WholeDetectorEqualsTheReferenceOnGeneratedSequences) {
  expect_same_runs(test::generated("pole", 30), "pole", Mode::stereo);
  expect_same_runs(test::generated("cable", 30), "cable", Mode::stereo);
  expect_same_runs(test::generated("cable", 30), "cable_mono", Mode::mono);
}
