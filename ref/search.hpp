#pragma once
// Reference stage 3, search: for each request, every edge of the target map
// on the segment that passes the gradient-direction and gradient-magnitude
// checks is a candidate; the result is their count, mean position along the
// segment and the variance of those positions.
#include <cmath>

#include "stages/candidates.hpp"

namespace thinobs::ref {

// The pixels a request visits, in order: p(t) rounded half up at
// t = t_min, t_min + 1, ..., t_max, each pixel once. Shared by every backend's tests.
struct SegmentPixel {
  int x, y;
  float t;
};
std::vector<SegmentPixel> segment_pixels(const SearchRequest& r, int width, int height);

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out, std::vector<float>* listed = nullptr);

}  // namespace thinobs::ref
