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
    return formulas::gradients_match(r.gx, r.gy, c.gx, c.gy, ratio2_, cos_max2_);
  }
  float ratio2() const { return ratio2_; }
  float cos_max2() const { return cos_max2_; }

 private:
  static float cos_max(const SearchParams& p) { return static_cast<float>(cos_deg(p.max_angle_deg)); }
  float ratio2_, cos_max2_;
};

// Count, mean and variance of one request's candidate positions, taken one
// at a time in the order found (formulas::summary_add: Welford's update in
// float, so that an OpenCL work-item without doubles computes the same bits).
class CandidateSummary {
 public:
  CandidateSummary() = default;
  CandidateSummary(float n, float mean, float m2) : n_(n), mean_(mean), m2_(m2) {}  // a summary made elsewhere (lanes)
  void add(float t) { formulas::summary_add(&n_, &mean_, &m2_, t); }
  SearchResult result() const {
    SearchResult r;
    r.count = static_cast<int>(n_);
    if (r.count > 0) r.mean_t = mean_, r.variance = m2_ / n_;
    return r;
  }

 private:
  float n_ = 0, mean_ = 0, m2_ = 0;
};

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out, std::vector<float>* listed = nullptr);

}  // namespace thinobs::ref
