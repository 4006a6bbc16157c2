#include "host/estimation/edge_threshold.hpp"

#include <algorithm>
#include <cmath>

namespace thinobs {

EdgeThreshold::EdgeThreshold(const EdgeParams& start, const ThresholdControl& control)
    : params_(start), control_(control), gain_(control.gain) {
  if (control_.target_edges > 0) params_.low_threshold = params_.high_threshold * control_.low_over_high;
}

void EdgeThreshold::update(int edge_count) {
  if (control_.target_edges <= 0) return;
  const int side = (edge_count > control_.target_edges) - (edge_count < control_.target_edges);
  if (side != 0 && last_side_ != 0)
    gain_ = side != last_side_ ? std::max(control_.min_gain, gain_ / 2) : std::min(control_.gain, gain_ * 2);
  if (side != 0) last_side_ = side;
  // Multiplicative, so the step is relative; bounded so that one odd frame cannot swing it far.
  const double ratio = std::clamp(std::max(edge_count, 1) / double(control_.target_edges), 0.25, 4.0);
  params_.high_threshold =
      std::clamp(params_.high_threshold * std::pow(ratio, gain_), control_.min_high, control_.max_high);
  params_.low_threshold = params_.high_threshold * control_.low_over_high;
}

bool EdgeThreshold::near_target(int edge_count) const {
  if (control_.target_edges <= 0) return true;
  const double ratio = edge_count / double(control_.target_edges);
  return ratio >= 0.8 && ratio <= 1.25;
}

}  // namespace thinobs
