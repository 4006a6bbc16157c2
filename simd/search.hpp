#pragma once
// SIMD stage 3, search: each request's segment is walked a lane group of
// steps at a time (positions, rounding, bounds and the edge map gathered on
// xsimd lanes), requests spread over the cores; the candidates' checks and
// positions are the shared ones (ref::CandidateCheck, position_on_segment).
// Equal to the reference, candidates in the same order.
#include <vector>

#include "host/stages.hpp"
#include "simd/per_thread.hpp"

namespace thinobs::simd {

struct SearchWorkspace {
  PerThreadVector<std::vector<float>> positions;  // per thread: one request's candidate positions
};

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out, SearchWorkspace& ws);

}  // namespace thinobs::simd
