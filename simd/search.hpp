#pragma once
// SIMD stage 3, search: each request's segment is walked a lane group of
// steps at a time (positions, rounding, bounds and the edge map gathered on
// xsimd lanes), requests spread over the cores; the candidates' checks and
// positions are the shared ones (ref::CandidateCheck, position_on_segment).
// Equal to the reference, candidates in the same order.
#include <vector>

#include "host/stages.hpp"

namespace thinobs::simd {

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out);

}  // namespace thinobs::simd
