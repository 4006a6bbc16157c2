#pragma once
// The scores of EVAL.md, sections 1 to 5, exactly as defined there: pixel
// classification and PR curve, completeness, depth accuracy, obstacle
// labelling (per frame, pooled in an Accumulator) and alarms (per sequence).
#include <array>
#include <cstdint>
#include <optional>
#include <opencv2/core.hpp>
#include <vector>

#include "host/types.hpp"

namespace thinobs::eval {

constexpr double kTau0 = 2.0;  // px
// tau1 of the PR sweep; the last is infinity.
const std::vector<double>& tau1_sweep();
// tau of the completeness curve.
const std::vector<double>& completeness_taus();

// Disparity errors of one class, pooled over frames. The median comes from a
// histogram of 1/256 px bins (exact to 0.004 px); the shares are exact.
class ErrorStats {
 public:
  void add(double err);
  void merge(const ErrorStats& o);
  std::uint64_t count() const { return count_; }
  std::optional<double> median() const;
  std::optional<double> share_below(double limit) const;  // limit is 1 or 3

 private:
  static constexpr int kBinsPerPx = 256, kMaxPx = 256;
  std::vector<std::uint64_t> bins_;  // last bin: everything from kMaxPx up
  std::uint64_t count_ = 0, below1_ = 0, below3_ = 0;
};

struct Accumulator {
  int frames_scored = 0;
  // Section 1, one entry per tau1.
  std::vector<std::uint64_t> tp, fp, fn, tn;
  // Section 2.
  std::uint64_t edge_pixels = 0;
  std::vector<std::uint64_t> covered;  // per completeness tau
  // ... and at any depth ("covered": completeness at an infinite tau), which
  // tells an edge that was missed from one given a wrong depth.
  std::uint64_t covered_any = 0;
  // Section 3.
  ErrorStats obstacle, background;
  // Section 4.
  std::uint64_t volume_pixels = 0, volume_recalled = 0, label_pixels = 0, label_correct = 0;

  Accumulator();
  void merge(const Accumulator& o);
};

// One scored frame. disparity: CV_32F, NaN (or inf) where the method gives
// none, or empty for no prediction at all; labels: CV_8U (255 = obstacle) or empty.
struct FrameInput {
  cv::Mat1f gt_disparity;  // 0, inf, NaN = unknown
  cv::Mat1b gt_obstacle;   // 255 = thin obstacle
  cv::Mat1f disparity;
  cv::Mat1b labels;
};
void score_frame(const FrameInput& in, const RectifiedGeometry& geometry, const Volume& volume, Accumulator& acc);

// Section 5, for one sequence; pooled for a set by `pool`.
struct AlarmScore {
  std::uint64_t hit_frames = 0, hits = 0, quiet_frames = 0, false_alarms = 0;
  std::optional<double> first_alarm_m;
  int collisions = 0;
  bool has_obstacle_run = false;

  std::optional<double> hit_rate() const;
  std::optional<double> false_alarm_rate() const;
};
AlarmScore score_alarms(const std::vector<GroundTruthFrame>& gt, const std::vector<ResultFrame>& run,
                        const Volume& volume);
// Counts summed, collisions summed, first_alarm_m the median over the sequences that have one.
AlarmScore pool(const std::vector<AlarmScore>& sequences);

// The PR curve and its area, as EVAL.md section 1 defines them.
struct PrPoint {
  double tau1;  // infinity for the last
  std::optional<double> precision, recall;  // none where TP+FP = 0 (or TP+FN = 0)
};
struct PrCurve {
  std::vector<PrPoint> points;  // one per tau1; the area uses those with both values
  std::optional<double> aucpr;
  std::optional<std::array<double, 2>> recall_range;
};
PrCurve pr_curve(const Accumulator& acc);

}  // namespace thinobs::eval
