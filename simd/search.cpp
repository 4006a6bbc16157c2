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

}  // namespace

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out) {
  const int W = target.mask.cols, H = target.mask.rows;
  out.resize(requests.size());
  alignas(64) float steps[kLanes];
  for (int k = 0; k < kLanes; ++k) steps[k] = static_cast<float>(k);
  const FloatLanes lane_steps = FloatLanes::load_aligned(steps);
  alignas(64) std::int32_t bit_of[kLanes];
  for (int k = 0; k < kLanes; ++k) bit_of[k] = 1 << k;
  const Lanes lane_bit = Lanes::load_aligned(bit_of);
  const int* index = target.index.ptr<int>(0);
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
        const Lanes edge = xsimd::select(visit, Lanes::gather(index, offset), Lanes(-1));
        // The lanes on an edge as bits, visited in lane order (few per group: no branch per lane).
        unsigned bits = static_cast<unsigned>(xsimd::hadd(xsimd::select(edge >= Lanes(0), lane_bit, Lanes(0))));
        if (!bits) continue;
        edge.store_aligned(found);
        for (; bits; bits &= bits - 1) {
          const EdgePixel& c = target.edges[found[__builtin_ctz(bits)]];
          if (matches(r, c)) summary.add(position_on_segment(r, c));
        }
      }
    }
    out[i] = summary.result();
  }
}

}  // namespace thinobs::simd
