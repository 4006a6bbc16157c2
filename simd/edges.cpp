#include "simd/edges.hpp"

#include "stages/threads.hpp"

#include <algorithm>

#include "simd/lanes.hpp"

namespace thinobs::simd {
inline namespace THINOBS_SIMD_ISA {

namespace {

// Row pass: dst[x] = sum_k taps[k] src[x + k], src padded by the radius on the
// left. The taps are symmetric, so pairs share a multiply (exact in integers).
void convolve_row(const std::int32_t* src, const std::vector<int>& taps, int n, std::int32_t* dst) {
  const int r = static_cast<int>(taps.size()) / 2;
  int x = 0;
  for (; x + kLanes <= n; x += kLanes) {
    Lanes sum = Lanes(taps[r]) * Lanes::load_unaligned(src + x + r);
    for (int k = 0; k < r; ++k)
      sum += Lanes(taps[k]) * (Lanes::load_unaligned(src + x + k) + Lanes::load_unaligned(src + x + 2 * r - k));
    sum.store_unaligned(dst + x);
  }
  for (; x < n; ++x) {
    std::int32_t sum = taps[r] * src[x + r];
    for (int k = 0; k < r; ++k) sum += taps[k] * (src[x + k] + src[x + 2 * r - k]);
    dst[x] = sum;
  }
}

// Column pass at row y: sum_k taps[k] rows(clamp(y + k - r), x), rounded half
// up to kBlurBits fractional bits. The rows of the taps are found once a row
// (`src`, 2r + 1 of them), not once a lane group.
struct ColumnPass {
  const std::vector<int>& taps;
  const std::int32_t* rows;
  int width, height;
  static constexpr int kShift = 2 * EdgePlan::kTapBits - EdgePlan::kBlurBits;
  int radius() const { return static_cast<int>(taps.size()) / 2; }
  void rows_for(int y, const std::int32_t** src) const {
    for (int k = 0; k <= 2 * radius(); ++k)
      src[k] = rows + static_cast<std::ptrdiff_t>(std::clamp(y + k - radius(), 0, height - 1)) * width;
  }
  Lanes at(const std::int32_t* const* src, int x) const {
    const int r = radius();
    Lanes sum = Lanes(taps[r]) * Lanes::load_unaligned(src[r] + x);
    for (int k = 0; k < r; ++k) sum += Lanes(taps[k]) * (Lanes::load_unaligned(src[k] + x) + Lanes::load_unaligned(src[2 * r - k] + x));
    return (sum + Lanes(1 << (kShift - 1))) >> kShift;
  }
  std::int32_t at_scalar(const std::int32_t* const* src, int x) const {
    const int r = radius();
    std::int32_t sum = taps[r] * src[r][x];
    for (int k = 0; k < r; ++k) sum += taps[k] * (src[k][x] + src[2 * r - k][x]);
    return (sum + (1 << (kShift - 1))) >> kShift;
  }
};

void replicate_border(std::int32_t* padded_row, int width) {
  padded_row[0] = padded_row[1];
  padded_row[width + 1] = padded_row[width];
}

// The crossing test and the thresholds of ref::edges, lane by lane: a zero
// crossing lies between 4-neighbours of opposite sign, and of the pair the
// pixel nearer to zero takes it (the left or upper one on a tie, so a right or
// lower neighbour wins ties: "first"). Replicated borders make an outside
// neighbour equal to the pixel, which never crosses, as in the reference.
template <class V, class Abs, class Select>
V level_of(V d, V left, V right, V up, V down, V gx, V gy, V high, V low, V boost_floor, Abs abs, Select select) {
  const V zero(0), ad = abs(d);
  const auto positive = d >= zero;
  const auto crosses = [&](V e, bool first) {
    const V ae = abs(e);
    return ((e >= zero) != positive) && (first ? ad <= ae : ad < ae);
  };
  const auto crossing = crosses(left, false) || crosses(right, true) || crosses(up, false) || crosses(down, true);
  const V m2 = gx * gx + gy * gy;
  // 4 marks a crossing, whatever its level (0, 1 or 2) below; 8 one that a
  // thin structure's boost could raise (stages/formulas.h).
  const V level = select(m2 >= high, V(2), select(m2 >= low, V(1), zero));
  const V raisable = select(!(m2 >= high) && m2 * V(THINOBS_LINE_BOOST_SQ) >= low && m2 >= boost_floor, V(8), zero);
  return select(crossing, V(4) + level + raisable, zero);
}

// The flank test (stages/formulas.h) at crossing (x, y) over the
// image's crossing marks and the gradients kept beside them.
bool line_flank(int x, int y, int W, int H, const std::uint8_t* crossing, const std::int16_t* grad_x,
                const std::int16_t* grad_y) {
  const auto at = [W](int u, int v) { return static_cast<std::size_t>(v) * W + u; };
  return formulas::line_flank(
      x, y, W, H, [&](int u, int v) { return crossing[at(u, v)] != 0; },
      [&](int u, int v, int* gx, int* gy) { *gx = grad_x[at(u, v)], *gy = grad_y[at(u, v)]; });
}

}  // namespace

void edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out, EdgeWorkspace& ws) {
  out.device_tag = 0;  // made here, on no device
  const int W = grey.cols, H = grey.rows, S = W + 2;
  const int r0 = static_cast<int>(plan.taps0.size()) / 2, r1 = static_cast<int>(plan.taps1.size()) / 2, rmax = std::max(r0, r1);
  const int threads = max_threads();
  if (ws.width != W || ws.height != H || static_cast<int>(ws.padded.size()) != threads) {
    ws.width = W, ws.height = H;
    const std::size_t n = static_cast<std::size_t>(W) * H;
    ws.rows0.assign(n, 0), ws.rows1.assign(n, 0);
    ws.blur0.assign(static_cast<std::size_t>(S) * H, 0), ws.dog.assign(static_cast<std::size_t>(S) * H, 0);
    ws.level.assign(n, 0), ws.crossing.assign(n, 0), ws.grad_x.assign(n, 0), ws.grad_y.assign(n, 0);
    ws.padded.assign(threads, {});
    ws.stack.assign(threads, {});
    ws.tap_rows.assign(threads, {});
  }
  for (auto& p : ws.padded) p.value.resize(static_cast<std::size_t>(W) + 2 * rmax);
  for (auto& t : ws.tap_rows) t.value.resize(plan.taps0.size() + plan.taps1.size());
  if (W == 0 || H == 0) {
    out.mask.create(H, W), out.index.create(H, W), out.edges.clear(), out.strong = 0;
    return;
  }

  // 1. Row passes of both blurs.
#pragma omp parallel for schedule(static)
  for (int y = 0; y < H; ++y) {
    std::int32_t* pad = ws.padded[thread_number()].value.data();
    const std::uint8_t* g = grey.ptr<std::uint8_t>(y);
    // Interior and borders apart: one loop with the clamp inside does not vectorise.
    std::copy(g, g + W, pad + rmax);
    std::fill(pad, pad + rmax, std::int32_t{g[0]});
    std::fill(pad + rmax + W, pad + 2 * rmax + W, std::int32_t{g[W - 1]});
    const std::size_t row = static_cast<std::size_t>(y) * W;
    convolve_row(pad + rmax - r0, plan.taps0, W, ws.rows0.data() + row);
    convolve_row(pad + rmax - r1, plan.taps1, W, ws.rows1.data() + row);
  }

  // 2. Column passes; the coarser blur only lives on in the DoG.
  const ColumnPass pass0{plan.taps0, ws.rows0.data(), W, H}, pass1{plan.taps1, ws.rows1.data(), W, H};
#pragma omp parallel for schedule(static)
  for (int y = 0; y < H; ++y) {
    std::int32_t* b0 = ws.blur0.data() + static_cast<std::size_t>(y) * S;
    std::int32_t* dog = ws.dog.data() + static_cast<std::size_t>(y) * S;
    const std::int32_t** src0 = ws.tap_rows[thread_number()].value.data();
    const std::int32_t** src1 = src0 + plan.taps0.size();
    pass0.rows_for(y, src0), pass1.rows_for(y, src1);
    int x = 0;
    for (; x + kLanes <= W; x += kLanes) {
      const Lanes v0 = pass0.at(src0, x);
      v0.store_unaligned(b0 + 1 + x);
      (pass1.at(src1, x) - v0).store_unaligned(dog + 1 + x);
    }
    for (; x < W; ++x) {
      b0[1 + x] = pass0.at_scalar(src0, x);
      dog[1 + x] = pass1.at_scalar(src1, x) - b0[1 + x];
    }
    replicate_border(b0, W);
    replicate_border(dog, W);
  }

  // 3. Crossings, gradients and thresholds.
  const auto padded_row = [&](const std::vector<std::int32_t>& a, int y) {
    return a.data() + static_cast<std::size_t>(std::clamp(y, 0, H - 1)) * S + 1;
  };
#pragma omp parallel for schedule(static)
  for (int y = 0; y < H; ++y) {
    const std::int32_t *dc = padded_row(ws.dog, y), *du = padded_row(ws.dog, y - 1), *dd = padded_row(ws.dog, y + 1);
    const std::int32_t *bc = padded_row(ws.blur0, y), *bu = padded_row(ws.blur0, y - 1), *bd = padded_row(ws.blur0, y + 1);
    std::uint8_t* level = ws.level.data() + static_cast<std::size_t>(y) * W;
    std::uint8_t* crossing = ws.crossing.data() + static_cast<std::size_t>(y) * W;
    std::int16_t* grad_x = ws.grad_x.data() + static_cast<std::size_t>(y) * W;
    std::int16_t* grad_y = ws.grad_y.data() + static_cast<std::size_t>(y) * W;
    const Lanes high(plan.high_sq), low(plan.low_sq), boost_floor(plan.boost_floor_sq);
    const auto lanes_abs = [](Lanes v) { return xsimd::abs(v); };
    const auto lanes_select = [](auto m, Lanes a, Lanes b) { return xsimd::select(m, a, b); };
    int x = 0;
    alignas(64) std::int32_t lv[kLanes];
    for (; x + kLanes <= W; x += kLanes) {
      const auto L = [](const std::int32_t* p) { return Lanes::load_unaligned(p); };
      const Lanes v = level_of(L(dc + x), L(dc + x - 1), L(dc + x + 1), L(du + x), L(dd + x), L(bc + x + 1) - L(bc + x - 1),
                               L(bd + x) - L(bu + x), high, low, boost_floor, lanes_abs, lanes_select);
      v.store_aligned(lv);
      for (int k = 0; k < kLanes; ++k) level[x + k] = static_cast<std::uint8_t>(lv[k] & 3), crossing[x + k] = static_cast<std::uint8_t>(lv[k] >> 2);
      if (plan.line_boost) {  // the gradient kept for the flank test (its magnitude fits 16 bits)
        alignas(64) std::int32_t g[kLanes];
        (L(bc + x + 1) - L(bc + x - 1)).store_aligned(g);
        for (int k = 0; k < kLanes; ++k) grad_x[x + k] = static_cast<std::int16_t>(g[k]);
        (L(bd + x) - L(bu + x)).store_aligned(g);
        for (int k = 0; k < kLanes; ++k) grad_y[x + k] = static_cast<std::int16_t>(g[k]);
      }

    }
    for (; x < W; ++x) {
      const auto scalar_abs = [](std::int32_t v) { return v < 0 ? -v : v; };
      const auto scalar_select = [](bool m, std::int32_t a, std::int32_t b) { return m ? a : b; };
      const std::int32_t v = level_of<std::int32_t>(dc[x], dc[x - 1], dc[x + 1], du[x], dd[x], bc[x + 1] - bc[x - 1],
                                                    bd[x] - bu[x], plan.high_sq, plan.low_sq, plan.boost_floor_sq, scalar_abs,
                                                    scalar_select);
      level[x] = static_cast<std::uint8_t>(v & 3), crossing[x] = static_cast<std::uint8_t>(v >> 2);
      grad_x[x] = static_cast<std::int16_t>(bc[x + 1] - bc[x - 1]), grad_y[x] = static_cast<std::int16_t>(bd[x] - bu[x]);
    }
  }
  // Thin structures' flanks, where a boost could raise the level: every
  // row's crossings are known by now.
  if (plan.line_boost) {
#pragma omp parallel for schedule(dynamic, 16)
    for (int y = 0; y < H; ++y) {
      std::uint8_t* level = ws.level.data() + static_cast<std::size_t>(y) * W;
      const std::uint8_t* crossing = ws.crossing.data() + static_cast<std::size_t>(y) * W;
      const std::size_t row = static_cast<std::size_t>(y) * W;
      for_each_byte_equal(crossing, W, 3, [&](int x) {  // a crossing the boost could raise
        if (!line_flank(x, y, W, H, ws.crossing.data(), ws.grad_x.data(), ws.grad_y.data())) return;
        const std::int64_t gx = ws.grad_x[row + x], gy = ws.grad_y[row + x];
        const std::int64_t boosted = (gx * gx + gy * gy) * THINOBS_LINE_BOOST_SQ;
        level[x] = boosted >= plan.high_sq ? 2 : 1;
      });
    }
  }

  // 4. Hysteresis: grow from the strong pixels through 8-connected candidates.
  // The set reached does not depend on the order, so each row band floods
  // its own rows depth-first, then takes as seeds the candidates that touch
  // a reached pixel across its borders, until no band finds one: the
  // reference's breadth-first result.
  out.mask.create(H, W);
  std::fill(out.mask.data, out.mask.data + static_cast<std::size_t>(W) * H, std::uint8_t{0});  // (setTo allocates)
  const int bands = threads;
  std::uint8_t* mask = out.mask.data;
  const std::uint8_t* level = ws.level.data();
  const auto at = [W](int x, int y) { return static_cast<std::size_t>(y) * W + x; };
  const auto flood = [&](std::vector<cv::Point>& stack, int y0, int y1) {
    while (!stack.empty()) {
      const cv::Point p = stack.back();
      stack.pop_back();
      for (int y = std::max(p.y - 1, y0); y <= std::min(p.y + 1, y1 - 1); ++y)
        for (int x = std::max(p.x - 1, 0); x <= std::min(p.x + 1, W - 1); ++x) {
          if (mask[at(x, y)] || level[at(x, y)] == 0) continue;
          mask[at(x, y)] = 255;
          stack.emplace_back(x, y);
        }
    }
  };
  // A candidate of row y, not yet reached, next to a reached pixel of row `other`.
  const auto seeds_across = [&](std::vector<cv::Point>& stack, int y, int other) {
    for (int x = 0; x < W; ++x) {
      if (level[at(x, y)] == 0 || mask[at(x, y)]) continue;
      for (int u = std::max(x - 1, 0); u <= std::min(x + 1, W - 1); ++u)
        if (mask[at(u, other)]) {
          stack.emplace_back(x, y);
          break;
        }
    }
  };
  int strong = 0;
#pragma omp parallel for schedule(static, 1) reduction(+ : strong)
  for (int b = 0; b < bands; ++b) {
    std::vector<cv::Point>& stack = ws.stack[b].value;
    stack.clear();
    const int y0 = H * b / bands, y1 = H * (b + 1) / bands;
    for (int y = y0; y < y1; ++y)
      for_each_byte_equal(level + at(0, y), W, 2, [&](int x) {
        mask[at(x, y)] = 255;
        stack.emplace_back(x, y);
      });
    strong += static_cast<int>(stack.size());
    flood(stack, y0, y1);
  }
  out.strong = strong;
  for (bool more = bands > 1; more;) {
    more = false;
#pragma omp parallel for schedule(static, 1) reduction(|| : more)
    for (int b = 0; b < bands; ++b) {  // only reads across the borders: no band writes yet
      std::vector<cv::Point>& stack = ws.stack[b].value;
      const int y0 = H * b / bands, y1 = H * (b + 1) / bands;
      if (y1 <= y0) continue;
      if (y0 > 0) seeds_across(stack, y0, y0 - 1);
      if (y1 < H) seeds_across(stack, y1 - 1, y1);
      more = more || !stack.empty();
    }
    if (!more) break;
#pragma omp parallel for schedule(static, 1)
    for (int b = 0; b < bands; ++b) {
      std::vector<cv::Point>& stack = ws.stack[b].value;
      const int y0 = H * b / bands, y1 = H * (b + 1) / bands;
      for (const cv::Point& p : stack) mask[at(p.x, p.y)] = 255;
      flood(stack, y0, y1);
    }
  }

  // 5. The edge list in raster order: each band counts its edges, then writes
  // them from its offset on, with its rows of the index, while they are in cache.
  const float scale = static_cast<float>(EdgePlan::kGradientScale);
  std::vector<int>& first = ws.band_first;
  first.assign(static_cast<std::size_t>(bands) + 1, 0);
#pragma omp parallel for schedule(static, 1)
  for (int b = 0; b < bands; ++b) {
    int n = 0;
    for (int y = H * b / bands; y < H * (b + 1) / bands; ++y) for_each_byte_equal(mask + at(0, y), W, 255, [&](int) { ++n; });
    first[b + 1] = n;
  }
  for (int b = 0; b < bands; ++b) first[b + 1] += first[b];
  out.edges.resize(static_cast<std::size_t>(first[bands]));
  out.index.create(H, W);
#pragma omp parallel for schedule(static, 1)
  for (int b = 0; b < bands; ++b) {
    int next = first[b];
    for (int y = H * b / bands; y < H * (b + 1) / bands; ++y) {
      const std::int32_t *dc = padded_row(ws.dog, y), *du = padded_row(ws.dog, y - 1), *dd = padded_row(ws.dog, y + 1);
      const std::int32_t *bc = padded_row(ws.blur0, y), *bu = padded_row(ws.blur0, y - 1), *bd = padded_row(ws.blur0, y + 1);
      int* index = out.index.ptr<int>(y);
      std::fill_n(index, W, -1);
      for_each_byte_equal(mask + at(0, y), W, 255, [&](int x) {
        EdgePixel& e = out.edges[static_cast<std::size_t>(next)];
        e.x = x, e.y = y;
        subpixel_crossing(x, y, dc[x], dc[x - 1], dc[x + 1], du[x], dd[x], e.sx, e.sy);
        e.gx = static_cast<float>(bc[x + 1] - bc[x - 1]) / scale;
        e.gy = static_cast<float>(bd[x] - bu[x]) / scale;
        e.magnitude = std::sqrt(e.gx * e.gx + e.gy * e.gy);
        index[x] = next++;
      });
    }
  }
}

}  // namespace THINOBS_SIMD_ISA
}  // namespace thinobs::simd
