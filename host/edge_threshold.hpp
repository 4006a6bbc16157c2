#pragma once
// Keeps the edge count near a target by moving the thresholds from frame to
// frame (REBVO's controller): more edges than wanted raise them, fewer lower
// them. Fixed thresholds: target 0.
#include "host/stages.hpp"

namespace thinobs {

struct ThresholdControl {
  int target_edges = 0;         // 0 = keep the thresholds fixed
  double low_over_high = 0.5;   // the weak threshold as a share of the strong one
  double min_high = 1, max_high = 100;  // grey levels / px
  double gain = 0.5;            // exponent of the correction: (count / target)^gain
};

class EdgeThreshold {
 public:
  EdgeThreshold(const EdgeParams& start, const ThresholdControl& control);
  const EdgeParams& params() const { return params_; }
  // After a frame gave `edge_count` edges: the thresholds for the next one.
  void update(int edge_count);
  // Is the count within 25 % of the target (always, with fixed thresholds)?
  bool near_target(int edge_count) const;

 private:
  EdgeParams params_;
  ThresholdControl control_;
};

}  // namespace thinobs
