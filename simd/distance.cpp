#include "simd/distance.hpp"

#include <omp.h>

#include <algorithm>
#include <climits>

#include "ref/distance.hpp"
#include "simd/lanes.hpp"

namespace thinobs::simd {

namespace {

// Phase 1 on columns [x0, x1): the nearest edge row in each column (the upper
// one on a tie) and its squared distance, none beyond R, as ref::distance.
template <class V, class Load, class Store, class Select>
void column_pass(const EdgeMap& edges, DistanceWorkspace& ws, int R2, int x0, int x1, int step, Load load, Store store,
                 Select select) {
  const int W = ws.width, H = ws.height;
  for (int x = x0; x < x1; x += step) store(ws.above.data() + x, V(-1)), store(ws.below.data() + x, V(-1));
  for (int y = 0; y < H; ++y) {
    const int* index = edges.index.ptr<int>(y);
    std::int32_t* row = ws.col_row.data() + static_cast<std::size_t>(y) * W;
    for (int x = x0; x < x1; x += step) {
      const V above = select(load(index + x) >= V(0), V(y), load(ws.above.data() + x));
      store(ws.above.data() + x, above);
      store(row + x, above);
    }
  }
  for (int y = H - 1; y >= 0; --y) {
    const int* index = edges.index.ptr<int>(y);
    std::int32_t* row_of = ws.col_row.data() + static_cast<std::size_t>(y) * W;
    std::int32_t* sq = ws.col_sq.data() + static_cast<std::size_t>(y) * W;
    const V yy(y);
    for (int x = x0; x < x1; x += step) {
      const V below = select(load(index + x) >= V(0), yy, load(ws.below.data() + x));
      store(ws.below.data() + x, below);
      V row = load(row_of + x);
      row = select((below >= V(0)) && ((row < V(0)) || (below - yy < yy - row)), below, row);
      store(row_of + x, row);
      const V d2 = (yy - row) * (yy - row);
      store(sq + x, select((row < V(0)) || (d2 > V(R2)), V(ref::kFarSquared), d2));
    }
  }
}

}  // namespace

void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out, DistanceWorkspace& ws) {
  const int W = edges.mask.cols, H = edges.mask.rows;
  const int R = std::max(0, params.max_px), R2 = R * R;
  const int threads = omp_get_max_threads();
  if (ws.width != W || ws.height != H || ws.radius != R || static_cast<int>(ws.padded.size()) != threads) {
    ws.width = W, ws.height = H, ws.radius = R;
    const std::size_t n = static_cast<std::size_t>(W) * H;
    ws.col_sq.assign(n, 0), ws.col_row.assign(n, 0);
    ws.above.assign(W, 0), ws.below.assign(W, 0);
    const std::size_t row = static_cast<std::size_t>(W) + kLanes;  // whole lane groups
    ws.padded.assign(threads, {std::vector<std::int32_t>(row + 2 * static_cast<std::size_t>(R), ref::kFarSquared)});
    ws.best.assign(threads, {std::vector<std::int32_t>(row)});
    ws.arg.assign(threads, {std::vector<std::int32_t>(row)});
  }
  out.squared.create(H, W);
  out.nearest.create(H, W);
  if (W == 0 || H == 0) return;

  // Phase 1: column bands of whole lane groups, one band per thread; the last
  // few columns (W not a multiple of the lanes) one at a time.
  const int vector_width = W / kLanes * kLanes, groups = vector_width / kLanes;
#pragma omp parallel for schedule(static, 1)
  for (int b = 0; b < threads; ++b) {
    const int x0 = groups * b / threads * kLanes, x1 = groups * (b + 1) / threads * kLanes;
    column_pass<Lanes>(
        edges, ws, R2, x0, x1, kLanes, [](const std::int32_t* p) { return Lanes::load_unaligned(p); },
        [](std::int32_t* p, Lanes v) { v.store_unaligned(p); }, [](auto m, Lanes a, Lanes c) { return xsimd::select(m, a, c); });
  }
  column_pass<std::int32_t>(
      edges, ws, R2, vector_width, W, 1, [](const std::int32_t* p) { return *p; }, [](std::int32_t* p, std::int32_t v) { *p = v; },
      [](bool m, std::int32_t a, std::int32_t c) { return m ? a : c; });

  // Phase 2: each row's window minima, lanes across the row; taking a column
  // only when strictly better, in increasing order, keeps the leftmost on a tie.
  alignas(64) std::int32_t lane_index[kLanes];
  for (int k = 0; k < kLanes; ++k) lane_index[k] = k;
  const Lanes lanes = Lanes::load_aligned(lane_index);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < H; ++y) {
    const int t = omp_get_thread_num();
    std::int32_t* G = ws.padded[t].value.data() + R;  // G[-R .. W + lanes + R) readable, "far" outside the row
    std::int32_t *best = ws.best[t].value.data(), *arg = ws.arg[t].value.data();
    const std::int32_t* col_sq = ws.col_sq.data() + static_cast<std::size_t>(y) * W;
    std::copy(col_sq, col_sq + W, G);
    for (int x = 0; x < W; x += kLanes) {
      Lanes b(ref::kFarSquared), a(-1);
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
    const std::int32_t* col_row = ws.col_row.data() + static_cast<std::size_t>(y) * W;
    int* sq = out.squared.ptr<int>(y);
    int* nearest = out.nearest.ptr<int>(y);
    for (int x = 0; x < W; ++x) {
      const bool none = best[x] > R2;
      sq[x] = none ? INT_MAX : best[x];
      nearest[x] = none ? -1 : edges.index(col_row[arg[x]], arg[x]);
    }
  }
}

}  // namespace thinobs::simd
