#include "tools/synth/trajectory.hpp"

#include <cmath>

#include "tools/synth/texture.hpp"

namespace thinobs::synth {

namespace {
constexpr double kDeg = M_PI / 180.0;
}

Trajectory::Trajectory(const TrajectoryParams& p) : p_(p) {
  for (int i = 0; i < 8; ++i) phase_[i] = 2 * M_PI * hash01(p.seed, 100 + i);
  // The planar path is the one quantity without a closed form: integrate the
  // velocity with RK4 on a fine grid (error far below a micrometre).
  const int n = static_cast<int>((p_.duration_s + 0.5 - t0_) / dt_) + 2;
  xy_.resize(n);
  const auto vel = [&](double t) {
    const double y = angles(t).yaw, v = speed(t);
    return Eigen::Vector2d(v * std::cos(y), v * std::sin(y));
  };
  // The path passes through the origin at t = 0: integrate from t0 and shift.
  xy_[0] = Eigen::Vector2d::Zero();
  for (int i = 1; i < n; ++i) {
    const double t = t0_ + (i - 1) * dt_;
    const auto k1 = vel(t), k2 = vel(t + dt_ / 2), k4 = vel(t + dt_);
    xy_[i] = xy_[i - 1] + dt_ / 6 * (k1 + 4 * k2 + k4);
  }
  const Eigen::Vector2d at_zero = planar_position(0);
  for (auto& q : xy_) q -= at_zero;
}

double Trajectory::speed(double t) const {
  return p_.speed * (1 + p_.speed_variation * std::sin(2 * M_PI * t / 4.0 + phase_[0]));
}

Trajectory::Angles Trajectory::angles(double t) const {
  const double wt = 2 * M_PI / p_.turn_period_s;
  const double A = p_.turn_amplitude_deg * kDeg;
  const double wv1 = 2 * M_PI * p_.vibration_hz, wv2 = 2 * M_PI * p_.vibration_hz * 1.618;
  const double V = p_.vibration_deg * kDeg;
  Angles a;
  // Weaving about the start heading, so that the robot keeps driving along +x.
  a.yaw = A * (std::sin(wt * t + phase_[1]) - std::sin(phase_[1])) + p_.curve_deg_s * kDeg * t;
  a.dyaw = A * wt * std::cos(wt * t + phase_[1]) + p_.curve_deg_s * kDeg;
  a.pitch = V * (0.7 * std::sin(wv1 * t + phase_[2]) + 0.3 * std::sin(wv2 * t + phase_[3]));
  a.dpitch = V * (0.7 * wv1 * std::cos(wv1 * t + phase_[2]) + 0.3 * wv2 * std::cos(wv2 * t + phase_[3]));
  a.roll = V * (0.6 * std::sin(wv2 * t + phase_[4]) + 0.4 * std::sin(wv1 * t + phase_[5]));
  a.droll = V * (0.6 * wv2 * std::cos(wv2 * t + phase_[4]) + 0.4 * wv1 * std::cos(wv1 * t + phase_[5]));
  return a;
}

double Trajectory::z(double t, int derivative) const {
  const double w = 2 * M_PI * p_.vibration_hz * 1.3;
  const double s = std::sin(w * t + phase_[6]), c = std::cos(w * t + phase_[6]);
  switch (derivative) {
    case 0: return p_.bob_m * s;
    case 1: return p_.bob_m * w * c;
    default: return -p_.bob_m * w * w * s;
  }
}

Eigen::Vector2d Trajectory::planar_position(double t) const {
  const double f = (t - t0_) / dt_;
  int i = static_cast<int>(std::floor(f));
  i = std::max(0, std::min(i, static_cast<int>(xy_.size()) - 2));
  const double a = f - i;
  return xy_[i] * (1 - a) + xy_[i + 1] * a;
}

Eigen::Isometry3d Trajectory::T_world_body(double t) const {
  const Angles a = angles(t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(a.yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a.pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(a.roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  const Eigen::Vector2d xy = planar_position(t);
  T.translation() = Eigen::Vector3d(xy.x(), xy.y(), z(t, 0));
  return T;
}

Eigen::Vector3d Trajectory::velocity_world(double t) const {
  const double y = angles(t).yaw, v = speed(t);
  return {v * std::cos(y), v * std::sin(y), z(t, 1)};
}

Eigen::Vector3d Trajectory::acceleration_world(double t) const {
  const Angles a = angles(t);
  const double v = speed(t);
  const double dv = p_.speed * p_.speed_variation * (2 * M_PI / 4.0) * std::cos(2 * M_PI * t / 4.0 + phase_[0]);
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {dv * c - v * a.dyaw * s, dv * s + v * a.dyaw * c, z(t, 2)};
}

Eigen::Vector3d Trajectory::angular_velocity_body(double t) const {
  // R = Rz(yaw) Ry(pitch) Rx(roll): body rates from the Euler-angle rates.
  const Angles a = angles(t);
  const double sp = std::sin(a.pitch), cp = std::cos(a.pitch), sr = std::sin(a.roll), cr = std::cos(a.roll);
  return {a.droll - a.dyaw * sp, a.dpitch * cr + a.dyaw * cp * sr, -a.dpitch * sr + a.dyaw * cp * cr};
}

double Trajectory::yaw_rate(double t) const { return angles(t).dyaw; }

}  // namespace thinobs::synth
