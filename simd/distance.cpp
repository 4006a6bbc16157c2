#include "simd/distance.hpp"

#include "stages/threads.hpp"

#include <algorithm>
#include <climits>

#include "simd/lanes.hpp"
#include "stages/candidates.hpp"

namespace thinobs::simd {
inline namespace THINOBS_SIMD_ISA {

namespace {

// Rows of one strip: its phase-1 rows, their halo of R rows and the index
// rows they read stay in cache, where whole-image phases went to memory.
constexpr int kStripRows = 32;

// Phase 1 for the rows [y0, y1) of columns [x0, x1): the nearest edge row in
// each column (the upper one on a tie) and its squared distance, "far" beyond
// R, as ref::distance. An edge more than R rows from the strip cannot be
// within R of it, so the sweeps start R rows outside the strip; the row they
// give then differs from ref's only where the distance is "far" anyway.
template <class V, class Load, class Store, class Select>
void column_pass(const EdgeMap& edges, DistanceStrip& strip, int R, int y0, int y1, int x0, int x1, int step, Load load,
                 Store store, Select select) {
  const int W = edges.index.cols, H = edges.index.rows, R2 = R * R;
  const auto row_in_strip = [&](std::vector<std::int32_t>& v, int y) {
    return v.data() + static_cast<std::size_t>(y - y0) * W;
  };
  for (int x = x0; x < x1; x += step) store(strip.above.data() + x, V(-1)), store(strip.below.data() + x, V(-1));
  for (int y = std::max(0, y0 - R); y < y1; ++y) {
    const int* index = edges.index.ptr<int>(y);
    std::int32_t* row = y >= y0 ? row_in_strip(strip.col_row, y) : nullptr;
    for (int x = x0; x < x1; x += step) {
      const V above = select(load(index + x) >= V(0), V(y), load(strip.above.data() + x));
      store(strip.above.data() + x, above);
      if (row) store(row + x, above);
    }
  }
  for (int y = std::min(H, y1 + R) - 1; y >= y0; --y) {
    const int* index = edges.index.ptr<int>(y);
    const V yy(y);
    if (y >= y1) {
      for (int x = x0; x < x1; x += step)
        store(strip.below.data() + x, select(load(index + x) >= V(0), yy, load(strip.below.data() + x)));
      continue;
    }
    std::int32_t *row_of = row_in_strip(strip.col_row, y), *sq = row_in_strip(strip.col_sq, y);
    for (int x = x0; x < x1; x += step) {
      const V below = select(load(index + x) >= V(0), yy, load(strip.below.data() + x));
      store(strip.below.data() + x, below);
      V row = load(row_of + x);
      row = select((below >= V(0)) && ((row < V(0)) || (below - yy < yy - row)), below, row);
      store(row_of + x, row);
      const V d2 = (yy - row) * (yy - row);
      store(sq + x, select((row < V(0)) || (d2 > V(R2)), V(kFarSquared), d2));
    }
  }
}

// Phase 2 of one row: the least (x - i)^2 + col_sq(i) over the columns i
// within R of each x, and that column (strip.best, strip.arg), lanes across
// the row; taking a column only when strictly better, in increasing order,
// keeps the leftmost on a tie.
//
// Where a squared distance and a column fit one int32 together (the
// detector's reach of about 10 px), the window is one min a tap: the least key
// v << column_bits | column is the least v and, on a tie, the leftmost
// column. A value beyond R^2 can only mean "none", so it is clamped to R^2 + 1.
struct WindowKeys {
  int column_bits = 1;
  bool fit = false;
  std::int32_t far = 0, column_mask = 0;
  WindowKeys(int W, int R) {
    while ((1 << column_bits) <= W) ++column_bits;
    fit = std::int64_t{2} * R * R + 2 < (std::int64_t{1} << (31 - column_bits));
    far = fit ? (R * R + 2) << column_bits : 0;
    column_mask = (1 << column_bits) - 1;
  }
};

Lanes lane_numbers() {
  alignas(64) std::int32_t k[kLanes];
  for (int i = 0; i < kLanes; ++i) k[i] = i;
  return Lanes::load_aligned(k);
}

void window_minima(const std::int32_t* col_sq, int W, int R, const WindowKeys& keys, const Lanes& lanes,
                   DistanceStrip& strip) {
  const int R2 = R * R;
  std::int32_t* G = strip.padded.data() + R;  // G[-R .. W + lanes + R) readable, "far" outside the row
  std::int32_t *best = strip.best.data(), *arg = strip.arg.data();
  if (keys.fit) {
    const int bits = keys.column_bits;
    std::fill(G - R, G, keys.far);
    std::fill(G + W, G + W + kLanes + R, keys.far);
    int i = 0;
    for (; i + kLanes <= W; i += kLanes)
      ((xsimd::min(Lanes::load_unaligned(col_sq + i), Lanes(R2 + 1)) << bits) + (Lanes(i) + lanes))
          .store_unaligned(G + i);
    for (; i < W; ++i) G[i] = (std::min(col_sq[i], R2 + 1) << bits) + i;
    for (int x = 0; x < W; x += kLanes) {
      Lanes key(keys.far);
      for (int d = -R; d <= R; ++d) key = xsimd::min(key, Lanes::load_unaligned(G + x + d) + Lanes((d * d) << bits));
      (key >> bits).store_unaligned(best + x);
      (key & Lanes(keys.column_mask)).store_unaligned(arg + x);
    }
    return;
  }
  std::fill(G - R, G, kFarSquared);
  std::fill(G + W, G + W + kLanes + R, kFarSquared);
  std::copy(col_sq, col_sq + W, G);
  for (int x = 0; x < W; x += kLanes) {
    Lanes b(kFarSquared), a(-1);
    const Lanes xs = Lanes(x) + lanes;
    for (int d = -R; d <= R; ++d) {
      const Lanes v = Lanes(d * d) + Lanes::load_unaligned(G + x + d);
      const auto better = v < b;
      b = xsimd::select(better, v, b);
      a = xsimd::select(better, xs + Lanes(d), a);
    }
    b.store_unaligned(best + x);
    a.store_unaligned(arg + x);
  }
}

// The row's output: the squared distance, and the nearest edge, found at its
// row in the chosen column (phase 1) in the index; "none" beyond R.
void nearest_edges(const EdgeMap& edges, const std::int32_t* col_row, const DistanceStrip& strip, int R2, int* sq,
                   int* nearest) {
  const int W = edges.index.cols;
  const int* index = edges.index.ptr<int>(0);
  const int stride = static_cast<int>(edges.index.step1());
  const std::int32_t *best = strip.best.data(), *arg = strip.arg.data();
  int x = 0;
  for (; x + kLanes <= W; x += kLanes) {
    const Lanes b = Lanes::load_unaligned(best + x);
    const auto none = b > Lanes(R2);
    const Lanes column = xsimd::select(none, Lanes(0), Lanes::load_unaligned(arg + x));
    const Lanes row = xsimd::select(none, Lanes(0), simd::gather(col_row, column));
    xsimd::select(none, Lanes(INT_MAX), b).store_unaligned(sq + x);
    xsimd::select(none, Lanes(-1), simd::gather(index, row * Lanes(stride) + column)).store_unaligned(nearest + x);
  }
  for (; x < W; ++x) {
    const bool none = best[x] > R2;
    sq[x] = none ? INT_MAX : best[x];
    nearest[x] = none ? -1 : edges.index(col_row[arg[x]], arg[x]);
  }
}

}  // namespace

void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out, DistanceWorkspace& ws) {
  const int W = edges.mask.cols, H = edges.mask.rows;
  const int R = std::max(0, params.max_px), R2 = R * R;
  const int threads = max_threads();
  if (ws.width != W || ws.height != H || ws.radius != R || static_cast<int>(ws.strip.size()) != threads) {
    ws.width = W, ws.height = H, ws.radius = R;
    const std::size_t strip = static_cast<std::size_t>(W) * kStripRows;
    const std::size_t row = static_cast<std::size_t>(W) + kLanes;  // whole lane groups
    ws.strip.assign(threads, {});
    for (auto& t : ws.strip) {
      DistanceStrip& b = t.value;
      b.col_sq.assign(strip, 0), b.col_row.assign(strip, 0), b.above.assign(W, 0), b.below.assign(W, 0);
      b.padded.assign(row + 2 * static_cast<std::size_t>(R), 0), b.best.assign(row, 0), b.arg.assign(row, 0);
    }
  }
  out.squared.create(H, W);
  out.nearest.create(H, W);
  if (W == 0 || H == 0) return;

  const int vector_width = W / kLanes * kLanes, strips = (H + kStripRows - 1) / kStripRows;
  const WindowKeys keys(W, R);
  const Lanes lanes = lane_numbers();
#pragma omp parallel for schedule(static)
  for (int s = 0; s < strips; ++s) {
    DistanceStrip& strip = ws.strip[thread_number()].value;
    const int y0 = s * kStripRows, y1 = std::min(H, y0 + kStripRows);
    // Phase 1: lane groups of columns; the last few columns (W not a multiple of the lanes) one at a time.
    column_pass<Lanes>(
        edges, strip, R, y0, y1, 0, vector_width, kLanes,
        [](const std::int32_t* p) { return Lanes::load_unaligned(p); },
        [](std::int32_t* p, Lanes v) { v.store_unaligned(p); },
        [](auto m, Lanes a, Lanes c) { return xsimd::select(m, a, c); });
    column_pass<std::int32_t>(
        edges, strip, R, y0, y1, vector_width, W, 1, [](const std::int32_t* p) { return *p; },
        [](std::int32_t* p, std::int32_t v) { *p = v; },
        [](bool m, std::int32_t a, std::int32_t c) { return m ? a : c; });
    // Phase 2, row by row.
    for (int y = y0; y < y1; ++y) {
      const std::size_t at = static_cast<std::size_t>(y - y0) * W;
      window_minima(strip.col_sq.data() + at, W, R, keys, lanes, strip);
      nearest_edges(edges, strip.col_row.data() + at, strip, R2, out.squared.ptr<int>(y), out.nearest.ptr<int>(y));
    }
  }
}

}  // namespace THINOBS_SIMD_ISA
}  // namespace thinobs::simd
