#pragma once
// What every backend's search and distance transform decide alike: the
// checks a candidate passes, the summary of a request's candidates, and the
// distance that stands for "none near".
#include "stages/stages.hpp"

namespace thinobs {

// "No edge near enough in this column": large, yet sums stay in 32 bits
// (the kernels get it as THINOBS_FAR_SQUARED from stages/formulas.h).
constexpr int kFarSquared = THINOBS_FAR_SQUARED;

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

}  // namespace thinobs
