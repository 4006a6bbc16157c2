#pragma once
// SIMD stage 3, search: each request's segment is walked a lane group of
// steps at a time (positions, rounding, bounds and a bitmap of the edges
// gathered on xsimd lanes), a stereo row taken as a run of the edge list
// without a walk; blocks of requests spread over the cores. The candidates'
// checks, positions and sums are the shared formulas (stages/formulas.h)
// on lanes. Equal to the reference, candidates in the same order.
#include <cstdint>
#include <vector>

#include "simd/isa.hpp"
#include "simd/per_thread.hpp"
#include "stages/stages.hpp"

namespace thinobs::simd {
inline namespace THINOBS_SIMD_ISA {

// One thread's candidates of a block of requests, in the order found.
struct SearchCandidates {
  std::vector<std::int32_t> edge, request;  // the target's edge, the request that found it
  std::vector<float> position;              // where it lies on the request's line
  std::vector<float> passes;                // 1: it passed the checks, 0: not
  std::size_t count = 0;
  // Room for `most` candidates (the buffers only grow).
  void reset(std::size_t most) {
    count = 0;
    if (edge.size() < most) edge.resize(most), request.resize(most), position.resize(most), passes.resize(most);
  }
  void add(std::int32_t e, std::int32_t q) { edge[count] = e, request[count] = q, ++count; }
};

// Kept from call to call: no allocation once warm.
struct SearchWorkspace {
  std::vector<std::uint32_t> edge_bits;    // the target map's edges, a bit a pixel, raster order
  std::vector<std::int32_t> edges_before;  // per word of edge_bits: the edges in the words before it
  std::vector<std::uint32_t> tile_bits;    // the same bits in tiles (simd/search.cpp's TileLayout): what the walks test
  PerThreadVector<SearchCandidates> candidates;
};

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out, SearchWorkspace& ws, std::vector<float>* listed = nullptr);

}  // namespace THINOBS_SIMD_ISA
}  // namespace thinobs::simd
