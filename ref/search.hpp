#pragma once
// Reference stage 3, search: for each request, every edge of the target map
// on the segment that passes the gradient-direction and gradient-magnitude
// checks is a candidate; the result is their count, mean position along the
// segment and the variance of those positions.
#include <cmath>

#include "host/stages.hpp"

namespace thinobs::ref {

// The pixels a request visits, in order: p(t) rounded half up at
// t = t_min, t_min + 1, ..., t_max, each pixel once. Shared by every backend's tests.
struct SegmentPixel {
  int x, y;
  float t;
};
std::vector<SegmentPixel> segment_pixels(const SearchRequest& r, int width, int height);

// The checks a candidate edge must pass against the query, in fixed float
// steps (every backend's candidates must agree): magnitudes within a factor of
// max_magnitude_ratio either way, directions within max_angle_deg, both
// compared squared (the sign of the dot product kept).
class CandidateCheck {
 public:
  explicit CandidateCheck(const SearchParams& p)
      : ratio2_(static_cast<float>(p.max_magnitude_ratio * p.max_magnitude_ratio)),
        cos_max2_(cos_max(p) * cos_max(p)) {}
  bool operator()(const SearchRequest& r, const EdgePixel& c) const {
    const float q2 = r.gx * r.gx + r.gy * r.gy, c2 = c.gx * c.gx + c.gy * c.gy;
    if (!(q2 > 0.0f) || !(c2 > 0.0f)) return false;
    if (c2 > ratio2_ * q2 || q2 > ratio2_ * c2) return false;
    const float dot = r.gx * c.gx + r.gy * c.gy;
    return dot > 0.0f && dot * dot >= cos_max2_ * q2 * c2;
  }

 private:
  static float cos_max(const SearchParams& p) { return static_cast<float>(cos_deg(p.max_angle_deg)); }
  float ratio2_, cos_max2_;
};

// Count, mean and variance of one request's candidate positions (in the order found).
inline SearchResult summarise_candidates(const std::vector<float>& ts) {
  SearchResult r;
  r.count = static_cast<int>(ts.size());
  if (ts.empty()) return r;
  double mean = 0, var = 0;
  for (float t : ts) mean += t;
  mean /= ts.size();
  for (float t : ts) var += (t - mean) * (t - mean);
  r.mean_t = static_cast<float>(mean);
  r.variance = static_cast<float>(var / ts.size());
  return r;
}

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out);

}  // namespace thinobs::ref
