#pragma once
// Keeps the edge count near a target by moving the thresholds from frame to
// frame (REBVO's controller): more edges than wanted raise them, fewer lower
// them. Fixed thresholds: target 0.
//
// The step adapts. Where the count falls steeply with the threshold (sensor
// noise just under it: about the fourth power in the 1280x720 bench scene), a
// fixed correction overshoots by more than it corrects, and the count swings
// from frame to frame (55,000 / 23,000 edges against a target of 36,000), so
// that the edges near the threshold are lost every other frame before they
// reach t_th. So the step halves each time the count crosses the target and
// doubles back, up to `gain`, while it stays on one side (a changing scene).
#include "stages/stages.hpp"

namespace thinobs {

struct ThresholdControl {
  int target_edges = 0;                 // 0 = keep the thresholds fixed
  double low_over_high = 0.5;           // the weak threshold as a share of the strong one
  double min_high = 1, max_high = 100;  // grey levels / px
  double gain = 0.5;                    // exponent of the correction, (count / target)^gain: its largest value
  double min_gain = 0.0625;             // the smallest it halves to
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
  double gain_;        // the step's exponent now
  int last_side_ = 0;  // the last count was over (+1) or under (-1) the target, or on it (0)
};

}  // namespace thinobs
