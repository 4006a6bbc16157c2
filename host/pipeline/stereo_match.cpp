#include "host/pipeline/stereo_match.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace thinobs {

namespace {

constexpr float kSamePlacePx = 0.25f;  // candidates this close are compared as one

// The left window's pixels and their sums, taken once for all candidates.
struct LeftWindow {
  int size = 0;              // (2r + 1)^2
  std::int64_t sum = 0, sum_sq = 0;
  std::uint8_t pixels[15 * 15];
};

LeftWindow left_window(const cv::Mat1b& left, int x, int y, int r) {
  LeftWindow w;
  const int W = left.cols, H = left.rows;
  for (int dy = -r; dy <= r; ++dy) {
    const uchar* row = left.ptr<uchar>(std::clamp(y + dy, 0, H - 1));
    for (int dx = -r; dx <= r; ++dx) {
      const std::uint8_t v = row[std::clamp(x + dx, 0, W - 1)];
      w.pixels[w.size++] = v;
      w.sum += v, w.sum_sq += v * v;
    }
  }
  return w;
}

// ZNCC of the left window with the right one centred at (xr, y), xr
// fractional: the right window's pixels interpolated along the row with one
// weight a, so that its sums follow from integer sums over the two
// neighbouring columns (r0 at floor(xr) + dx, r1 one to the right).
double correlation(const LeftWindow& l, const cv::Mat1b& right, int y, double xr, int r) {
  const int W = right.cols, H = right.rows;
  const int x0 = static_cast<int>(std::floor(xr));
  const double a = xr - x0, b = 1 - a;
  // Sums of at most 15 * 15 products of bytes: exact in 32 bits.
  std::int32_t s0 = 0, s1 = 0, s00 = 0, s01 = 0, s11 = 0, l0 = 0, l1 = 0;
  int k = 0;
  const bool inside = x0 - r >= 0 && x0 + r + 1 < W;
  std::uint8_t strip[16];  // the row's 2r + 2 pixels from x0 - r on
  for (int dy = -r; dy <= r; ++dy) {
    const uchar* row = right.ptr<uchar>(std::clamp(y + dy, 0, H - 1));
    if (inside) std::copy(row + x0 - r, row + x0 + r + 2, strip);
    else for (int j = 0; j < 2 * r + 2; ++j) strip[j] = row[std::clamp(x0 - r + j, 0, W - 1)];
    for (int j = 0; j <= 2 * r; ++j, ++k) {
      const std::int32_t v0 = strip[j], v1 = strip[j + 1], lv = l.pixels[k];
      s0 += v0, s1 += v1, s00 += v0 * v0, s01 += v0 * v1, s11 += v1 * v1, l0 += lv * v0, l1 += lv * v1;
    }
  }
  const double n = l.size;
  const double sr = b * s0 + a * s1, srr = b * b * s00 + 2 * a * b * s01 + a * a * s11, slr = b * l0 + a * l1;
  const double vl = l.sum_sq - static_cast<double>(l.sum) * l.sum / n, vr = srr - sr * sr / n;
  const double c = slr - static_cast<double>(l.sum) * sr / n;
  if (!(vl > 0 && vr > 0)) return -1;
  return c / std::sqrt(vl * vr);
}

}  // namespace

StereoChoice choose_stereo_match(const cv::Mat1b& left, const cv::Mat1b& right, int x, int y, const float* t, int n,
                                 const StereoMatchParams& p) {
  StereoChoice out;
  if (n <= 0) return out;
  const int r = std::clamp(p.window_radius, 0, 7);  // strip[16] holds 2r + 2
  const LeftWindow l = left_window(left, x, y, r);
  thread_local std::vector<double> score;
  score.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    // The same edge found on the band's other rows lies at the same place: compared once.
    int same = -1;
    for (int j = 0; j < k && same < 0; ++j)
      if (std::abs(t[j] - t[k]) < kSamePlacePx) same = j;
    score[k] = same >= 0 ? score[same] : correlation(l, right, y, x - static_cast<double>(t[k]), r);
    out.best = std::max(out.best, score[k]);
  }
  if (!(out.best > p.min_correlation)) return out;
  const double limit = (1 - out.best) * p.equal_merit_factor + p.equal_merit_floor;
  thread_local std::vector<float> equal;
  equal.clear();
  for (int k = 0; k < n; ++k)
    if (1 - score[k] <= limit) equal.push_back(t[k]);
  const double best = out.best;
  out = stereo_places(equal.data(), static_cast<int>(equal.size()), p);
  out.best = best;
  return out;
}

StereoChoice stereo_places(const float* t, int n, const StereoMatchParams& p) {
  StereoChoice out;
  if (n <= 0) return out;
  double mean = 0, m2 = 0;
  thread_local std::vector<float> sorted;
  sorted.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    ++out.count;
    const double d = t[k] - mean;
    mean += d / out.count;
    m2 += d * (t[k] - mean);
    // Insertion into the sorted positions (a handful).
    int j = k;
    for (; j > 0 && sorted[j - 1] > t[k]; --j) sorted[j] = sorted[j - 1];
    sorted[j] = t[k];
  }
  out.mean = mean;
  out.variance = m2 / out.count;
  // Places: runs of the sorted positions without a gap wider than same_place_px.
  out.places = 1;
  for (int k = 1; k < n; ++k) out.places += sorted[k] - sorted[k - 1] > p.same_place_px;
  return out;
}

}  // namespace thinobs
