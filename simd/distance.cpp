#include "simd/distance.hpp"

#include <omp.h>

#include <climits>

#include "ref/distance.hpp"
#include "simd/lanes.hpp"

namespace thinobs::simd {

namespace {

// Phase 1 on columns [x0, x1): the nearest edge row in each column (the upper
// one on a tie) and its squared distance, as ref::distance's phase 1.
template <class V, class Load, class Store, class Select>
void column_pass(const EdgeMap& edges, DistanceWorkspace& ws, int x0, int x1, int step, Load load, Store store, Select select) {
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
      store(sq + x, select(row < V(0), V(ref::kFarSquared), (yy - row) * (yy - row)));
    }
  }
}

}  // namespace

void distance(const EdgeMap& edges, DistanceField& out, DistanceWorkspace& ws) {
  const int W = edges.mask.cols, H = edges.mask.rows;
  const int threads = omp_get_max_threads();
  if (ws.width != W || ws.height != H || static_cast<int>(ws.scratch.size()) != threads) {
    ws.width = W, ws.height = H;
    const std::size_t n = static_cast<std::size_t>(W) * H;
    ws.col_sq.assign(n, 0), ws.col_row.assign(n, 0);
    ws.above.assign(W, 0), ws.below.assign(W, 0);
    ws.scratch.assign(threads, {std::vector<int>(4 * static_cast<std::size_t>(W))});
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
        edges, ws, x0, x1, kLanes, [](const std::int32_t* p) { return Lanes::load_unaligned(p); },
        [](std::int32_t* p, Lanes v) { v.store_unaligned(p); }, [](auto m, Lanes a, Lanes c) { return xsimd::select(m, a, c); });
  }
  column_pass<std::int32_t>(
      edges, ws, vector_width, W, 1, [](const std::int32_t* p) { return *p; }, [](std::int32_t* p, std::int32_t v) { *p = v; },
      [](bool m, std::int32_t a, std::int32_t c) { return m ? a : c; });

  // Phase 2: rows over the cores.
#pragma omp parallel for schedule(static)
  for (int y = 0; y < H; ++y) {
    int* s = ws.scratch[omp_get_thread_num()].value.data();
    int *t = s + W, *argmin = t + W, *minimum = argmin + W;
    const std::int32_t* G = ws.col_sq.data() + static_cast<std::size_t>(y) * W;
    const std::int32_t* col_row = ws.col_row.data() + static_cast<std::size_t>(y) * W;
    ref::lower_envelope(G, W, s, t, argmin, minimum);
    int* sq = out.squared.ptr<int>(y);
    int* nearest = out.nearest.ptr<int>(y);
    for (int u = 0; u < W; ++u) {
      const int i = argmin[u];
      const bool none = G[i] >= ref::kFarSquared;
      sq[u] = none ? INT_MAX : minimum[u];
      nearest[u] = none ? -1 : edges.index(col_row[i], i);
    }
  }
}

}  // namespace thinobs::simd
