#include "ref/edges.hpp"

#include <cstdlib>
#include <deque>

namespace thinobs::ref {

namespace {
int clamp(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }
}  // namespace

cv::Mat1w blur(const cv::Mat1b& grey, const std::vector<int>& taps) {
  const int W = grey.cols, H = grey.rows, r = static_cast<int>(taps.size()) / 2;
  // Rows first: at most 255 * 256, exact in 32 bits.
  cv::Mat1i rows(H, W);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      int sum = 0;
      for (int k = -r; k <= r; ++k) sum += taps[k + r] * grey(y, clamp(x + k, 0, W - 1));
      rows(y, x) = sum;
    }
  // Then columns: at most 255 * 256 * 256, scaled by 2^16; keep 4 fractional bits.
  const int shift = 2 * EdgePlan::kTapBits - EdgePlan::kBlurBits;
  cv::Mat1w out(H, W);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      int sum = 0;
      for (int k = -r; k <= r; ++k) sum += taps[k + r] * rows(clamp(y + k, 0, H - 1), x);
      out(y, x) = static_cast<unsigned short>((sum + (1 << (shift - 1))) >> shift);
    }
  return out;
}

void edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out) {
  out.device_tag = 0;  // made here, on no device
  const int W = grey.cols, H = grey.rows;
  const cv::Mat1w b0 = blur(grey, plan.taps0), b1 = blur(grey, plan.taps1);
  cv::Mat1i dog(H, W);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) dog(y, x) = int(b1(y, x)) - int(b0(y, x));

  // Zero crossings: between two 4-neighbours of opposite DoG sign (zero
  // counts as positive); of the pair, the pixel nearer to zero takes it, the
  // left or upper one on a tie.
  cv::Mat1b crossing(H, W, uchar(0));
  cv::Mat1i gx(H, W), gy(H, W);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int d = dog(y, x);
      const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
      for (int k = 0; k < 4 && !crossing(y, x); ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= W || ny[k] >= H) continue;
        const int e = dog(ny[k], nx[k]);
        if ((d >= 0) == (e >= 0)) continue;
        const bool first = k == 1 || k == 3;  // this pixel is the left / upper one of the pair
        crossing(y, x) = std::abs(d) < std::abs(e) || (std::abs(d) == std::abs(e) && first);
      }
      gx(y, x) = int(b0(y, clamp(x + 1, 0, W - 1))) - int(b0(y, clamp(x - 1, 0, W - 1)));
      gy(y, x) = int(b0(clamp(y + 1, 0, H - 1), x)) - int(b0(clamp(y - 1, 0, H - 1), x));
    }
  // A thin structure's flank: the first crossing along its gradient line,
  // either way, is its other flank (stages/formulas.h).
  const auto flank = [&](int x, int y) {
    return formulas::line_flank(
        x, y, W, H, [&](int u, int v) { return crossing(v, u) != 0; },
        [&](int u, int v, int* g_x, int* g_y) { *g_x = gx(v, u), *g_y = gy(v, u); });
  };
  // 0 = nothing, 1 = weak candidate, 2 = strong.
  cv::Mat1b level(H, W, uchar(0));
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!crossing(y, x)) continue;
      std::int64_t m2 = std::int64_t{gx(y, x)} * gx(y, x) + std::int64_t{gy(y, x)} * gy(y, x);
      // Only where the boost could raise the level is the walk taken.
      if (plan.line_boost && m2 < plan.high_sq && m2 * THINOBS_LINE_BOOST_SQ >= plan.low_sq && m2 >= plan.boost_floor_sq &&
          flank(x, y))
        m2 *= THINOBS_LINE_BOOST_SQ;
      level(y, x) = m2 >= plan.high_sq ? 2 : (m2 >= plan.low_sq ? 1 : 0);
    }

  // Hysteresis: weak candidates 8-connected to a strong one, through candidates, are kept.
  out.mask.create(H, W);
  out.mask.setTo(0);
  std::deque<cv::Point> todo;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      if (level(y, x) == 2) {
        out.mask(y, x) = 255;
        todo.emplace_back(x, y);
      }
  out.strong = static_cast<int>(todo.size());
  while (!todo.empty()) {
    const cv::Point p = todo.front();
    todo.pop_front();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = p.x + dx, y = p.y + dy;
        if (x < 0 || y < 0 || x >= W || y >= H || out.mask(y, x) || level(y, x) == 0) continue;
        out.mask(y, x) = 255;
        todo.emplace_back(x, y);
      }
  }

  out.index.create(H, W);
  out.index.setTo(-1);
  out.edges.clear();
  const float scale = static_cast<float>(EdgePlan::kGradientScale);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!out.mask(y, x)) continue;
      out.index(y, x) = static_cast<int>(out.edges.size());
      EdgePixel e;
      e.x = x, e.y = y;
      subpixel_crossing(x, y, dog(y, x), dog(y, clamp(x - 1, 0, W - 1)), dog(y, clamp(x + 1, 0, W - 1)),
                        dog(clamp(y - 1, 0, H - 1), x), dog(clamp(y + 1, 0, H - 1), x), e.sx, e.sy);
      e.gx = gx(y, x) / scale;
      e.gy = gy(y, x) / scale;
      e.magnitude = std::sqrt(e.gx * e.gx + e.gy * e.gy);
      out.edges.push_back(e);
    }
}

}  // namespace thinobs::ref
