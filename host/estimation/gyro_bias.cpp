#include "host/estimation/gyro_bias.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace thinobs {

namespace {

// Two unit vectors across u: the axes a tilt of u turns about.
Eigen::Matrix<double, 3, 2> across(const Eigen::Vector3d& u) {
  const Eigen::Vector3d a = std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = u.cross(a).normalized();
  Eigen::Matrix<double, 3, 2> E;
  E << e1, u.cross(e1);
  return E;
}

Eigen::Matrix3d tilt_axes(const Eigen::Vector3d& u) { return Eigen::Matrix3d::Identity() - u * u.transpose(); }

}  // namespace

GyroBias::GyroBias(const TrackerParams& p) : params_(p) {
  P_.block<3, 3>(kBias, kBias) = p.gyro_bias_sigma * p.gyro_bias_sigma * Eigen::Matrix3d::Identity();
}

MotionPrior GyroBias::corrected(const MotionPrior& raw, double dt) const {
  MotionPrior p = raw;
  if (!raw.gyro) return p;
  p.T_new_current.linear() = exp_rotation(rate_error_ * dt) * raw.T_new_current.linear();
  p.rotation_sigma = rotation_sigma(dt);
  return p;
}

double GyroBias::rotation_sigma(double dt) const {
  const double bias_var = P_.block<3, 3>(kBias, kBias).trace() / 3;
  return std::max(params_.gyro_rotation_sigma, std::sqrt(bias_var * dt * dt));  // the bias turns dt times its rate
}

void GyroBias::update(const MotionPrior& raw, double dt, const TrackResult* tracked) {
  if (!raw.gyro || !(dt > 0) || !params_.learn_gyro_bias) return;
  const MotionPrior used = corrected(raw, dt);  // what the tracker started from
  const Eigen::Vector3d rate_before = rate_error_;
  if (raw.up_current && params_.gravity_tilt_sigma > 0) {
    if (up_)
      observe_gravity(*raw.up_current);
    else
      start_gravity(*raw.up_current);
  }
  predict(corrected(raw, dt).T_new_current.linear(), dt);
  if (!tracked || tracked->lost) return;

  const double prior_var = used.rotation_sigma * used.rotation_sigma;
  // Per axis: the edges alone would have put the rotation y off the prior,
  // E[y y'] = prior_var + edge_var; the tracked pose moved share * y,
  // share = prior_var / (prior_var + edge_var) = 1 - posterior / prior variance.
  const double share = std::clamp(1 - tracked->covariance.topLeftCorner<3, 3>().trace() / 3 / prior_var, 0.05, 1.0);
  // Off the prior as gravity has just corrected it.
  const Eigen::Vector3d y =
      log_rotation(tracked->T_new_current.linear() * used.T_new_current.linear().transpose()) / share -
      (rate_error_ - rate_before) * dt;
  const double edge_var = prior_var * (1 - share) / share;
  const double noise_var = edge_var + params_.gyro_rotation_sigma * params_.gyro_rotation_sigma;
  // A bias larger than expected (an uncalibrated gyro): y 3 sigma off. Its
  // size is what this frame shows.
  const double shown_var = y.squaredNorm() / 3 / (dt * dt);
  if (y.squaredNorm() / 3 > 9 * (prior_var + edge_var) && shown_var > P_.block<3, 3>(kBias, kBias).trace() / 3) {
    P_.middleRows<3>(kBias).setZero();
    P_.middleCols<3>(kBias).setZero();
    P_.block<3, 3>(kBias, kBias) = shown_var * Eigen::Matrix3d::Identity();
  }
  // y / dt measures what is left of the bias and the edges' pull, with the
  // edges' error and the gyro's noise.
  Eigen::Matrix<double, 3, kN> H = Eigen::Matrix<double, 3, kN>::Zero();
  H.middleCols<3>(kBias) = H.middleCols<3>(kPull) = dt * Eigen::Matrix3d::Identity();
  observe<3>(y - H * x_, H, noise_var * Eigen::Matrix3d::Identity());
}

void GyroBias::start_gravity(const Eigen::Vector3d& up) {
  up_ = up.normalized();
  // The carried up direction starts as the accelerometer's: off the true one
  // by the accelerometer's tilt and its noise.
  const double accel_var = params_.accel_tilt_sigma * params_.accel_tilt_sigma;
  const double noise_var = params_.gravity_tilt_sigma * params_.gravity_tilt_sigma;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  P_.block<3, 3>(kTilt, kTilt) = (accel_var + noise_var) * I;
  P_.block<3, 3>(kTilt, kAccel) = P_.block<3, 3>(kAccel, kTilt) = -accel_var * I;
  P_.block<3, 3>(kAccel, kAccel) = accel_var * I;
  P_.block<3, 3>(kPull, kPull) = params_.edge_pull_sigma * params_.edge_pull_sigma * tilt_axes(*up_);
}

void GyroBias::observe_gravity(const Eigen::Vector3d& up_measured) {
  // The accelerometer's up is the true one tilted by its own tilt, and the
  // true one is the carried one tilted by the carried error:
  // up x measured = both tilts, across up.
  const Eigen::Matrix<double, 3, 2> E = across(*up_);
  const Eigen::Vector2d z = E.transpose() * up_->cross(up_measured.normalized());
  Eigen::Matrix<double, 2, kN> H = Eigen::Matrix<double, 2, kN>::Zero();
  H.middleCols<3>(kTilt) = H.middleCols<3>(kAccel) = E.transpose();
  const Eigen::Matrix2d noise = params_.gravity_tilt_sigma * params_.gravity_tilt_sigma * Eigen::Matrix2d::Identity();
  const Eigen::Vector2d innovation = z - H * x_;
  // A jolt (a bump, a collision) turns the specific force off gravity by
  // more than any tilt: not an observation of it.
  const Eigen::Matrix2d S = H * P_ * H.transpose() + noise;
  if (innovation.dot(S.ldlt().solve(innovation)) > 16) return;
  observe<2>(innovation, H, noise);
}

void GyroBias::predict(const Eigen::Matrix3d& R_new_current, double dt) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double walk_var = params_.gyro_bias_walk * params_.gyro_bias_walk * dt;
  if (!up_) {  // the bias alone
    P_.block<3, 3>(kBias, kBias) += walk_var * I;
    return;
  }
  const double keep = params_.edge_pull_time > 0 ? std::exp(-dt / params_.edge_pull_time) : 0;
  Matrix F = Matrix::Identity();
  F.block<3, 3>(kPull, kPull) = keep * I;
  // The carried up turns with the corrected gyro, and the bias left turns it off.
  F.block<3, 3>(kTilt, kTilt) = R_new_current;
  F.block<3, 3>(kTilt, kBias) = dt * I;
  x_ = F * x_;
  P_ = F * P_ * F.transpose();
  P_.block<3, 3>(kBias, kBias) += walk_var * I;
  P_.block<3, 3>(kPull, kPull) +=
      params_.edge_pull_sigma * params_.edge_pull_sigma * (1 - keep * keep) * tilt_axes(*up_);
  P_.block<3, 3>(kTilt, kTilt) += params_.gyro_rotation_sigma * params_.gyro_rotation_sigma * I;
  up_ = (R_new_current * *up_).normalized();
}

template <int M>
void GyroBias::observe(const Eigen::Matrix<double, M, 1>& innovation, const Eigen::Matrix<double, M, kN>& H,
                       const Eigen::Matrix<double, M, M>& noise) {
  const Eigen::Matrix<double, M, M> S = H * P_ * H.transpose() + noise;
  const Eigen::Matrix<double, kN, M> K = S.ldlt().solve(H * P_).transpose();
  x_ += K * innovation;
  P_ -= K * S * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  fold();
}

void GyroBias::fold() {
  rate_error_ += x_.segment<3>(kBias);
  x_.segment<3>(kBias).setZero();
  if (up_) *up_ = (exp_rotation(x_.segment<3>(kTilt)) * *up_).normalized();
  x_.segment<3>(kTilt).setZero();
}

}  // namespace thinobs
