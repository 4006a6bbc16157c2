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

double GyroBias::rotation_sigma(double dt) const {
  return std::max(params_.gyro_rotation_sigma, std::sqrt(bias_var_ * dt * dt));  // the bias turns dt times its rate
}

void GyroBias::update(const MotionPrior& raw, double dt, const TrackResult& tracked) {
  if (!raw.gyro || tracked.lost || !(dt > 0) || !params_.learn_gyro_bias) return;
  const MotionPrior prior = corrected(raw, dt);
  const double prior_var = prior.rotation_sigma * prior.rotation_sigma;
  // Scalar per axis: the edges alone would have put the rotation y off the
  // corrected prior, E[y y'] = prior_var + edge_var; the tracked pose moved
  // share * y, share = prior_var / (prior_var + edge_var) = 1 - posterior / prior variance.
  const double share = std::clamp(1 - tracked.covariance.topLeftCorner<3, 3>().trace() / 3 / prior_var, 0.05, 1.0);
  const Eigen::Vector3d y =
      log_rotation(tracked.T_new_current.linear() * prior.T_new_current.linear().transpose()) / share;
  const double edge_var = prior_var * (1 - share) / share;
  const double noise_var = edge_var + params_.gyro_rotation_sigma * params_.gyro_rotation_sigma;
  // A bias larger than expected (an uncalibrated gyro): y 3 sigma off. Its
  // size is what this frame shows.
  if (y.squaredNorm() / 3 > 9 * (prior_var + edge_var))
    bias_var_ = std::max(bias_var_, y.squaredNorm() / 3 / (dt * dt));
  // Kalman filter on the bias [rad/s]: y / dt measures what is left of it,
  // with the edges' error and the gyro's noise.
  const double K = bias_var_ / (bias_var_ + noise_var / (dt * dt));
  rate_error_ += K * y / dt;
  bias_var_ = (1 - K) * bias_var_ + std::pow(params_.gyro_bias_walk, 2) * dt;
}

}  // namespace thinobs
