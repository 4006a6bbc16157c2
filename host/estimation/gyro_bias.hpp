#pragma once
// The gyro's bias, learnt from tracking and from gravity. A gyro's integrated
// rotation is the tracker's best prior (its noise over a frame is tens of
// microradians), but its bias adds the same rotation every frame: 0.003 rad/s
// is 1.5e-4 rad a frame at 20 Hz, several times the noise. With the gyro's
// prior loose, the edges set the rotation, and they trade pitch for vertical
// translation (distant edges cannot tell them apart): a steady 0.3 mm a frame
// of vertical error, which fakes a tenth of a cable's vertical parallax 1 m
// ahead, the parallax its depth comes from (docs/DETECTOR.md). Each tracked
// frame tells how far the rotation was off the gyro's, and how well it knows
// (the tracker's covariance); a Kalman filter on the bias weighs them, and the
// bias is taken out of the next priors. The filter's variance is the prior's
// weight in the tracker: edges that err (a wall ahead cannot tell pitch from
// vertical translation) move the estimate little and do not loosen the
// prior. A bias larger than expected (an uncalibrated gyro) is taken as what
// the first frame that shows it says, rather than holding the pose on a
// wrong rotation.
//
// The edges' error is not always noise: a view of the floor alone pulls the
// pitch the same way frame after frame (white_wall), and the
// edges alone cannot tell that pull from a bias. Gravity can, for the two
// axes it sees (pitch and roll): the up direction carried by the corrected
// gyro drifts off the accelerometer's (the wheels' acceleration taken out) by
// what is left of the bias, and not by what the edges err. So where the
// priors bring an up direction, the filter also holds
//   - the edges' pull on the tilt axes, a rate that lasts seconds
//     (edge_pull_sigma, edge_pull_time);
//   - the tilt of the gyro-carried up direction (gravity_tilt_sigma a frame);
//   - the accelerometer's own tilt (its bias; accel_tilt_sigma), told apart
//     from the carried tilt as the robot turns.
// Without one it is the edges' filter alone, as above.
#include <Eigen/Core>
#include <optional>

#include "host/estimation/motion_prior.hpp"
#include "host/estimation/tracker.hpp"

namespace thinobs {

class GyroBias {
 public:
  // Uses p.gyro_rotation_sigma, learn_gyro_bias, gyro_bias_sigma, gyro_bias_walk,
  // gravity_tilt_sigma, accel_tilt_sigma, edge_pull_sigma and edge_pull_time.
  explicit GyroBias(const TrackerParams& p);
  // The prior, its rotation corrected by the bias learnt so far and its
  // rotation_sigma set (a prior whose rotation is not the gyro's: unchanged).
  // dt: the frame's time [s].
  MotionPrior corrected(const MotionPrior& raw, double dt) const;
  // The rotation sigma [rad] the corrected prior has over a frame of dt.
  double rotation_sigma(double dt) const;
  // A frame whose prior was `corrected(raw, dt)`: tracked from it, or nullptr
  // where it was not tracked (lost, or mono without a map), which learns from
  // raw's up direction alone.
  void update(const MotionPrior& raw, double dt, const TrackResult* tracked);
  // The gyro prior's rotation error per second (new camera frame) as learnt:
  // the true rotation is about exp(rate_error * dt) times the gyro's.
  Eigen::Vector3d rate_error() const { return rate_error_; }
  // The edges' pull on the rotation as learnt [rad/s] (0 without gravity).
  Eigen::Vector3d edge_pull() const { return x_.segment<3>(kPull); }

 private:
  // State: the bias's error left after rate_error_, the edges' pull, the
  // carried up direction's tilt error, the accelerometer's tilt. The first
  // and third are folded into rate_error_ and up_ after each observation.
  static constexpr int kBias = 0, kPull = 3, kTilt = 6, kAccel = 9, kN = 12;
  using Vector = Eigen::Matrix<double, kN, 1>;
  using Matrix = Eigen::Matrix<double, kN, kN>;

  void start_gravity(const Eigen::Vector3d& up);
  void observe_gravity(const Eigen::Vector3d& up_measured);
  void predict(const Eigen::Matrix3d& R_new_current, double dt);
  template <int M>
  void observe(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, kN>& H,
               const Eigen::Matrix<double, M, M>& noise);
  void fold();

  TrackerParams params_;
  Eigen::Vector3d rate_error_ = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> up_;  // the gyro-carried up direction, current camera frame
  Vector x_ = Vector::Zero();
  Matrix P_ = Matrix::Zero();
};

}  // namespace thinobs
