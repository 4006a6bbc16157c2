#include "tools/synth/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tools/synth/texture.hpp"

namespace thinobs::synth {

namespace {
constexpr double kDeg = M_PI / 180.0;

// The smooth step 6x^5 - 15x^4 + 10x^3 on [0, 1], its derivatives and its integral from 0.
double step(double x) { return x * x * x * (x * (6 * x - 15) + 10); }
double step_d1(double x) { return 30 * x * x * (1 - x) * (1 - x); }
double step_d2(double x) { return 60 * x * (1 - x) * (1 - 2 * x); }
double step_integral(double x) { return x * x * x * x * (x * (x - 3) + 2.5); }

// An event's window: 0 outside it, 1 on its hold, smooth steps between; its
// derivatives, and its integral from the event's start.
struct Window {
  double w = 0, dw = 0, ddw = 0, area = 0;
};
Window window(const MotionEvent& e, double t) {
  Window out;
  const double s = e.start_s, d = e.duration_s, r = std::min(e.ramp_s, d / 2);
  if (t <= s) return out;
  if (t >= s + d) {
    out.area = d - r;
  } else if (t < s + r) {
    const double x = (t - s) / r;
    out.w = step(x), out.dw = step_d1(x) / r, out.ddw = step_d2(x) / (r * r), out.area = r * step_integral(x);
  } else if (t <= s + d - r) {
    out.w = 1, out.area = 0.5 * r + (t - s - r);
  } else {
    const double x = (s + d - t) / r;
    out.w = step(x), out.dw = -step_d1(x) / r, out.ddw = step_d2(x) / (r * r);
    out.area = 0.5 * r + (d - 2 * r) + r * (0.5 - step_integral(x));
  }
  return out;
}
}  // namespace

Trajectory::Trajectory(const TrajectoryParams& p) : p_(p) {
  for (std::size_t i = 0; i < p_.events.size(); ++i) {
    const MotionEvent& e = p_.events[i];
    if (!(e.duration_s > 0) || !(e.ramp_s > 0) || !(e.start_s >= 0))
      throw std::invalid_argument("a motion event needs a start >= 0, a duration > 0 and a ramp > 0");
    if (i > 0 && e.start_s < p_.events[i - 1].start_s + p_.events[i - 1].duration_s)
      throw std::invalid_argument("motion events overlap (each must end before the next starts)");
  }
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

Trajectory::Envelope Trajectory::envelope(double t) const {
  Envelope e;
  e.driving_time = t;
  for (const MotionEvent& ev : p_.events) {
    const Window w = window(ev, t);
    const double depth = ev.kind == MotionEvent::Kind::reverse ? 2 : 1;  // the speed's factor goes to 1 - depth
    e.speed -= depth * w.w, e.dspeed -= depth * w.dw;
    e.driving_time -= depth * w.area;
    if (ev.kind == MotionEvent::Kind::reverse) continue;
    e.shake -= w.w, e.dshake -= w.dw, e.ddshake -= w.ddw;
    if (ev.kind != MotionEvent::Kind::turn) continue;
    // The heading turns while the robot stands, between the ramps.
    const double r = std::min(ev.ramp_s, ev.duration_s / 2), hold = ev.duration_s - 2 * r;
    if (!(hold > 0)) continue;
    const double x = (t - ev.start_s - r) / hold;
    if (x >= 1) e.turned += ev.yaw_deg * kDeg;
    else if (x > 0) e.turned += ev.yaw_deg * kDeg * step(x), e.dturned += ev.yaw_deg * kDeg * step_d1(x) / hold;
  }
  return e;
}

double Trajectory::speed(double t) const {
  return p_.speed * (1 + p_.speed_variation * std::sin(2 * M_PI * t / 4.0 + phase_[0])) * envelope(t).speed;
}

Trajectory::Angles Trajectory::angles(double t) const {
  const double wt = 2 * M_PI / p_.turn_period_s;
  const double A = p_.turn_amplitude_deg * kDeg;
  const double wv1 = 2 * M_PI * p_.vibration_hz, wv2 = 2 * M_PI * p_.vibration_hz * 1.618;
  const double V = p_.vibration_deg * kDeg;
  const Envelope e = envelope(t);
  const double tau = e.driving_time;  // the steering's clock; its rate is e.speed
  Angles a;
  // Weaving about the start heading, so that the robot keeps driving along +x.
  a.yaw = A * (std::sin(wt * tau + phase_[1]) - std::sin(phase_[1])) + p_.curve_deg_s * kDeg * tau + e.turned;
  a.dyaw = (A * wt * std::cos(wt * tau + phase_[1]) + p_.curve_deg_s * kDeg) * e.speed + e.dturned;
  const double pitch = V * (0.7 * std::sin(wv1 * t + phase_[2]) + 0.3 * std::sin(wv2 * t + phase_[3]));
  const double dpitch = V * (0.7 * wv1 * std::cos(wv1 * t + phase_[2]) + 0.3 * wv2 * std::cos(wv2 * t + phase_[3]));
  const double roll = V * (0.6 * std::sin(wv2 * t + phase_[4]) + 0.4 * std::sin(wv1 * t + phase_[5]));
  const double droll = V * (0.6 * wv2 * std::cos(wv2 * t + phase_[4]) + 0.4 * wv1 * std::cos(wv1 * t + phase_[5]));
  a.pitch = pitch * e.shake, a.dpitch = dpitch * e.shake + pitch * e.dshake;
  a.roll = roll * e.shake, a.droll = droll * e.shake + roll * e.dshake;
  return a;
}

double Trajectory::z(double t, int derivative) const {
  const double w = 2 * M_PI * p_.vibration_hz * 1.3;
  const double s = std::sin(w * t + phase_[6]), c = std::cos(w * t + phase_[6]);
  const Envelope e = envelope(t);  // the bob fades with the shake
  switch (derivative) {
    case 0: return p_.bob_m * s * e.shake;
    case 1: return p_.bob_m * w * c * e.shake + p_.bob_m * s * e.dshake;
    default: return -p_.bob_m * w * w * s * e.shake + p_.bob_m * (2 * w * c * e.dshake + s * e.ddshake);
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
  const Envelope e = envelope(t);
  const double base = p_.speed * (1 + p_.speed_variation * std::sin(2 * M_PI * t / 4.0 + phase_[0]));
  const double dbase = p_.speed * p_.speed_variation * (2 * M_PI / 4.0) * std::cos(2 * M_PI * t / 4.0 + phase_[0]);
  const double dv = dbase * e.speed + base * e.dspeed;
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
