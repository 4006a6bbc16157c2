#pragma once
// SIMD stage 3, search: each request's segment is walked a lane group of
// steps at a time (positions, rounding, bounds and a bitmap of the edges
// gathered on xsimd lanes), requests spread over the cores; the candidates' checks and
// positions are the shared ones (ref::CandidateCheck, position_on_segment).
// Equal to the reference, candidates in the same order.
#include <cstdint>
#include <vector>

#include "host/stages.hpp"

namespace thinobs::simd {

// Kept from call to call: no allocation once warm.
struct SearchWorkspace {
  std::vector<std::uint32_t> edge_bits;     // the target map's edges, a bit a pixel, raster order
  std::vector<std::int32_t> edges_before;  // per word of edge_bits: the edges in the words before it
};

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out, SearchWorkspace& ws);

}  // namespace thinobs::simd
