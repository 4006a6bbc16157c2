#pragma once
// What the equivalence tests of the simd and OpenCL backends share: the test
// images, the comparisons with the reference, the random search requests and
// the whole-detector comparison.
//
// Tolerance: none. Every decision is integer (blur, DoG, gradient,
// thresholds, hysteresis, distances) and every real value (subpixel
// crossings, gradients in grey levels, candidate positions and their mean and
// variance) comes from the same expressions (stages/formulas.h) in the
// same order without fused multiply-adds and with correctly rounded division
// and square root, so the outputs are equal bit for bit; a test that needed a
// tolerance would be hiding a difference in steps.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "fixtures.hpp"
#include "host/io/csv.hpp"
#include "host/pipeline/backends.hpp"
#include "tools/console.hpp"
#include "tools/io/pfm.hpp"
#include "tools/run.hpp"

namespace thinobs::test {

// Noise smoothed at a few scales: edges of every orientation, curvature and strength.
inline cv::Mat1b random_image(int w, int h, unsigned seed) {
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

// Odd and even sizes down to one pixel, a generated frame and the Middlebury Aloe view.
inline std::vector<cv::Mat1b> test_images() {
  std::vector<cv::Mat1b> images = {random_image(1, 1, 1), random_image(7, 3, 2), random_image(641, 479, 3),
                                   random_image(17, 33, 4), random_image(320, 240, 5)};
  const std::filesystem::path frames = generated("pole", 2) / "mav0" / "cam0" / "data";
  for (const auto& f : std::filesystem::directory_iterator(frames)) {
    images.push_back(cv::imread(f.path().string(), cv::IMREAD_GRAYSCALE));
    break;
  }
  images.push_back(cv::imread((data_dir() / "middlebury-aloe" / "aloeL.jpg").string(), cv::IMREAD_GRAYSCALE));
  for (const auto& m : images) EXPECT_FALSE(m.empty());
  return images;
}

inline std::string size_of(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

inline void expect_equal_maps(const EdgeMap& a, const EdgeMap& b, const std::string& what) {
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

inline EdgeParams with_thresholds(double high, double low) {
  EdgeParams p;
  p.high_threshold = high, p.low_threshold = low;
  return p;
}

// The flank boost's noise floor (EdgeParams::boost_floor) set too.
inline EdgeParams with_boost_floor(EdgeParams p, double floor) {
  p.boost_floor = floor;
  return p;
}

// Requests from the target's own edges, moved and turned a little, along rows
// (stereo: exactly, either way, and nearly) and at every angle (epipolar),
// some partly off the image; then rows and lines far along them, where float
// steps skip pixels (a backend that assumes one pixel a step gets it wrong), an
// empty and a reversed segment.
inline std::vector<SearchRequest> random_requests(const EdgeMap& target, int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<SearchRequest> requests;
  for (int k = 0; k < n; ++k) {
    const EdgePixel& e = target.edges[rng() % target.edges.size()];
    SearchRequest q;
    const float angle = k % 2 ? 3.14159265f : 3.14159265f * u(rng);
    q.dir_x = std::cos(angle), q.dir_y = std::sin(angle);
    if (k % 4 == 1) q.dir_x = k % 8 == 1 ? -1.0f : 1.0f, q.dir_y = 0.0f;
    q.origin_x = e.sx + 6 * u(rng), q.origin_y = e.sy + 6 * u(rng);
    q.t_min = k % 5 == 0 ? 0.0f : 20 * u(rng);
    q.t_max = q.t_min + (k % 7 == 0 ? 70.0f : 12 * (u(rng) + 1));
    q.gx = e.gx * (1 + 0.4f * u(rng)), q.gy = e.gy * (1 + 0.4f * u(rng));
    requests.push_back(q);
  }
  const EdgePixel& e = target.edges.front();
  SearchRequest far;  // at 2e7 floats are 2 apart: the steps' pixels are every other one, some twice
  far.dir_x = -1, far.dir_y = 0, far.origin_x = 2e7f + static_cast<float>(e.x), far.origin_y = e.sy;
  far.t_min = 2e7f - 40, far.t_max = 2e7f + 40, far.gx = e.gx, far.gy = e.gy;
  requests.push_back(far);
  for (int k = 0; k < 40; ++k) {  // farther, at every angle: floats 8 or 32 apart, steps up to 16 or 64 pixels
    const EdgePixel& through = target.edges[rng() % target.edges.size()];
    const float angle = 3.14159265f * u(rng), along = k % 2 ? 1e8f : 4e8f;
    SearchRequest q = far;
    q.dir_x = std::cos(angle), q.dir_y = std::sin(angle);
    q.origin_x = through.sx - along * q.dir_x, q.origin_y = through.sy - along * q.dir_y;
    q.t_min = along - 400, q.t_max = along + 400, q.gx = through.gx, q.gy = through.gy;
    requests.push_back(q);
  }
  requests.push_back(SearchRequest{});
  SearchRequest reversed;
  reversed.t_min = 5, reversed.t_max = 2;
  requests.push_back(reversed);
  return requests;
}

// Two backends' searches of the same requests into the same map, result for
// result and listed position for listed position; `first` gets the first
// backend's results.
inline void expect_same_search(Backend& a, Backend& b, const EdgeMap& target, const std::vector<SearchRequest>& requests,
                               const std::string& what, std::vector<SearchResult>& first, const SearchParams& params = {}) {
  std::vector<SearchResult> second;
  std::vector<float> listed_a, listed_b;
  a.search(target, requests, params, first, &listed_a);
  b.search(target, requests, params, second, &listed_b);
  ASSERT_EQ(first.size(), second.size()) << what;
  const std::size_t K = static_cast<std::size_t>(params.max_listed);
  for (std::size_t i = 0; i < first.size(); ++i) {
    ASSERT_TRUE(first[i].count == second[i].count && first[i].mean_t == second[i].mean_t &&
                first[i].variance == second[i].variance)
        << what << " request " << i << ": " << first[i].count << " / " << second[i].count << " candidates";
    for (std::size_t k = 0; k < std::min<std::size_t>(K, static_cast<std::size_t>(first[i].count)); ++k)
      ASSERT_EQ(listed_a[i * K + k], listed_b[i * K + k]) << what << " request " << i << " candidate " << k;
  }
}

// The searches' settings the equivalence tests try: the defaults, and a row
// band with fewer listed places than some searches find (and more).
inline std::vector<SearchParams> search_settings() {
  SearchParams banded, wide;
  banded.row_band = 1, banded.max_listed = 6;
  wide.row_band = 2, wide.max_listed = 40;
  return {SearchParams{}, banded, wide};
}

// The whole detector on `backend` against ref, frame by frame: the same alarms,
// obstacle-edge counts and disparities (and the run really was on `backend`).
inline void expect_same_runs(const std::string& backend, const std::filesystem::path& seq_dir, const std::string& name,
                             Mode mode) {
  namespace fs = std::filesystem;
  const Sequence seq = Sequence::open(seq_dir);
  std::vector<fs::path> outs;
  for (const std::string& b : {std::string("ref"), backend}) {
    cli::RunOptions o;
    o.config.backend = b;
    o.config.mode = mode;
    outs.push_back(scratch(backend + "_vs_ref_" + name + "_" + b));
    ASSERT_EQ(cli::run_detector(seq, outs.back(), o), static_cast<int>(seq.frame_count()));
    std::ifstream summary(outs.back() / "summary.json");
    ASSERT_EQ(nlohmann::json::parse(summary).at("backend").get<std::string>(), b) << name;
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
  std::cout << name << " on " << backend << ": " << a.size() << " frames, " << alarms << " with an alarm, identical\n";
}

}  // namespace thinobs::test
