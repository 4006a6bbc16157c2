#pragma once
// The gyro's bias, learnt from tracking. A gyro's integrated rotation is the
// tracker's best prior (its noise over a frame is tens of microradians), but
// its bias adds the same rotation every frame: 0.003 rad/s is 1.5e-4 rad a
// frame at 20 Hz, several times the noise. With the gyro's prior loose, the
// edges set the rotation, and they trade pitch for vertical translation
// (distant edges cannot tell them apart): a steady 0.3 mm a frame of vertical
// error, which fakes a tenth of a cable's vertical parallax 1 m ahead, the
// parallax its depth comes from (docs/DETECTOR.md). Each tracked frame tells
// how far the rotation was off the gyro's, and how well it knows (the
// tracker's covariance); a Kalman filter on the bias weighs them, and the
// bias is taken out of the next priors. The filter's variance is the prior's
// weight in the tracker: edges that err (a wall ahead cannot tell pitch from
// vertical translation) move the estimate little and do not loosen the
// prior. A bias larger than expected (an uncalibrated gyro) is taken as what
// the first frame that shows it says, rather than holding the pose on a
// wrong rotation.
#include <Eigen/Core>

#include "host/motion_prior.hpp"
#include "host/tracker.hpp"

namespace thinobs {

class GyroBias {
 public:
  // Uses p.gyro_rotation_sigma, learn_gyro_bias, gyro_bias_sigma and gyro_bias_walk.
  explicit GyroBias(const TrackerParams& p) : params_(p), bias_var_(p.gyro_bias_sigma * p.gyro_bias_sigma) {}
  // The prior, its rotation corrected by the bias learnt so far and its
  // rotation_sigma set (a prior whose rotation is not the gyro's: unchanged).
  // dt: the frame's time [s].
  MotionPrior corrected(const MotionPrior& raw, double dt) const;
  // The rotation sigma [rad] the corrected prior has over a frame of dt.
  double rotation_sigma(double dt) const;
  // A frame tracked from `corrected(raw, dt)`.
  void update(const MotionPrior& raw, double dt, const TrackResult& tracked);
  // The gyro prior's rotation error per second (new camera frame) as learnt:
  // the true rotation is about exp(rate_error * dt) times the gyro's.
  const Eigen::Vector3d& rate_error() const { return rate_error_; }

 private:
  TrackerParams params_;
  Eigen::Vector3d rate_error_ = Eigen::Vector3d::Zero();
  double bias_var_;  // of rate_error_, per axis [rad^2/s^2]
};

}  // namespace thinobs
