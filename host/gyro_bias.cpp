#include "host/gyro_bias.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace thinobs {

MotionPrior GyroBias::corrected(const MotionPrior& raw, double dt) const {
  MotionPrior p = raw;
  if (!raw.gyro) return p;
  p.T_new_current.linear() = exp_rotation(rate_error_ * dt) * raw.T_new_current.linear();
  p.rotation_sigma = rotation_sigma(dt);
  return p;
}

double GyroBias::error_var_at(double dt) const {
  if (error_var_ < 0) return std::pow(params_.gyro_bias_sigma * dt, 2);
  // A bias's error grows with the time: a frame after a skipped one has twice the rotation error.
  const double scale = dt / error_dt_;
  return error_var_ * scale * scale;
}

double GyroBias::rotation_sigma(double dt) const {
  return std::max(params_.gyro_rotation_sigma, std::sqrt(error_var_at(dt)));
}

void GyroBias::update(const MotionPrior& raw, double dt, const TrackResult& tracked) {
  if (!raw.gyro || tracked.lost || !(dt > 0)) return;
  const MotionPrior prior = corrected(raw, dt);
  const Eigen::Matrix3d& used = prior.T_new_current.linear();
  const double prior_var = prior.rotation_sigma * prior.rotation_sigma;
  const Eigen::Matrix3d& R = tracked.T_new_current.linear();
  const double gain = params_.gyro_bias_gain;
  rate_error_ += gain * (log_rotation(R * raw.T_new_current.linear().transpose()) / dt - rate_error_);
  // The corrected prior's error: how far the edges alone would have moved the
  // rotation off it. A tight prior holds the tracked pose near itself however
  // wrong it is, so the tracked move is divided by the share the edges had in
  // it (1 - posterior variance / prior variance).
  const double edge_share = std::clamp(1 - tracked.covariance.topLeftCorner<3, 3>().trace() / 3 / prior_var, 0.1, 1.0);
  const double seen = log_rotation(R * used.transpose()).squaredNorm() / 3 / (edge_share * edge_share);
  // Averaged over frames; at once when a frame is 3 sigma off (a bias larger than expected, not yet learnt).
  const double before = error_var_ >= 0 ? error_var_at(dt) : prior_var;
  error_var_ = seen > 9 * std::max(before, prior_var) ? seen : before + gain * (seen - before);
  error_dt_ = dt;
}

}  // namespace thinobs
