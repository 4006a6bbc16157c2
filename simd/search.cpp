#include "simd/search.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "ref/search.hpp"
#include "simd/lanes.hpp"

namespace thinobs::simd {

namespace {

using FloatLanes = xsimd::batch<float>;
static_assert(FloatLanes::size == Lanes::size, "float and int32 lanes of one width");

// The pixel p(t) rounded half up, as ref::segment_pixels computes it (no fused
// multiply-add anywhere: the build says -ffp-contract=off).
void pixel_at(const SearchRequest& r, FloatLanes t, Lanes& x, Lanes& y) {
  const FloatLanes half(0.5f);
  x = xsimd::batch_cast<std::int32_t>(xsimd::floor(FloatLanes(r.origin_x) + t * FloatLanes(r.dir_x) + half));
  y = xsimd::batch_cast<std::int32_t>(xsimd::floor(FloatLanes(r.origin_y) + t * FloatLanes(r.dir_y) + half));
}

// One bit a pixel where the map has an edge, and before each word of 32 the
// number of edges in the words before it. An epipolar segment crosses rows,
// a new cache line of the index map (4 bytes a pixel) nearly every step; the
// bits and counts are a 16th of it and stay in cache. With the edges in raster
// order (EdgeMap's contract, checked here) an edge's index is its rank among
// the bits; otherwise (a map made by hand) the index map says it.
bool mark_edges(const EdgeMap& map, SearchWorkspace& ws) {
  const std::size_t W = static_cast<std::size_t>(map.mask.cols), words = W * static_cast<std::size_t>(map.mask.rows) / 32 + 1;
  ws.edge_bits.assign(words, 0u);
  ws.edges_before.resize(words);
  bool raster_order = true;
  std::size_t last = 0;
  for (std::size_t i = 0; i < map.edges.size(); ++i) {
    const std::size_t at = static_cast<std::size_t>(map.edges[i].y) * W + static_cast<std::size_t>(map.edges[i].x);
    raster_order = raster_order && (i == 0 || at > last);
    last = at;
    ws.edge_bits[at / 32] |= 1u << (at % 32);
  }
  std::int32_t before = 0;
  for (std::size_t w = 0; w < words; ++w) {
    ws.edges_before[w] = before;
    before += __builtin_popcount(ws.edge_bits[w]);
  }
  return raster_order;
}

}  // namespace

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out, SearchWorkspace& ws) {
  const int W = target.mask.cols, H = target.mask.rows;
  out.resize(requests.size());
  const bool by_rank = mark_edges(target, ws);
  alignas(64) float steps[kLanes];
  for (int k = 0; k < kLanes; ++k) steps[k] = static_cast<float>(k);
  const FloatLanes lane_steps = FloatLanes::load_aligned(steps);
  const int* index = target.index.ptr<int>(0);
  const auto* words = reinterpret_cast<const std::int32_t*>(ws.edge_bits.data());
  const ref::CandidateCheck matches(params);

#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const SearchRequest& r = requests[i];
    ref::CandidateSummary summary;
    if (r.t_max >= r.t_min) {
      const int steps_total = static_cast<int>(std::floor(r.t_max - r.t_min)) + 1;
      alignas(64) std::int32_t found[kLanes];
      for (int k0 = 0; k0 < steps_total; k0 += kLanes) {
        // Step k visits p(t_min + k); it is skipped outside the image or on the pixel of step k - 1.
        const FloatLanes k = FloatLanes(static_cast<float>(k0)) + lane_steps;
        Lanes x, y, px, py;
        pixel_at(r, FloatLanes(r.t_min) + k, x, y);
        pixel_at(r, FloatLanes(r.t_min) + (k - FloatLanes(1.0f)), px, py);
        const Lanes step = xsimd::batch_cast<std::int32_t>(k);
        const auto inside = (x >= Lanes(0)) && (y >= Lanes(0)) && (x < Lanes(W)) && (y < Lanes(H)) && (step < Lanes(steps_total));
        const auto repeat = (step > Lanes(0)) && (x == px) && (y == py);
        const auto visit = inside && !repeat;
        const Lanes offset = xsimd::select(visit, y * Lanes(W) + x, Lanes(0));
        const Lanes word = simd::gather(words, offset >> 5);
        unsigned bits = lane_bits(visit && ((word >> (offset & Lanes(31))) & Lanes(1)) != Lanes(0));
        if (!bits) continue;
        offset.store_aligned(found);
        for (; bits; bits &= bits - 1) {
          const std::int32_t at = found[__builtin_ctz(bits)];
          const std::uint32_t earlier = ws.edge_bits[at >> 5] & ((1u << (at & 31)) - 1u);
          const EdgePixel& c = target.edges[by_rank ? ws.edges_before[at >> 5] + __builtin_popcount(earlier) : index[at]];
          if (matches(r, c)) summary.add(position_on_segment(r, c));
        }
      }
    }
    out[i] = summary.result();
  }
}

}  // namespace thinobs::simd
