#include "host/estimation/motion_prior.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace thinobs {

std::optional<Eigen::Isometry3d> interpolate_pose(const std::vector<PoseSample>& poses, Timestamp t) {
  if (poses.empty() || t < poses.front().t || t > poses.back().t) return std::nullopt;
  const auto it = std::lower_bound(poses.begin(), poses.end(), t, [](const PoseSample& p, Timestamp v) { return p.t < v; });
  if (it->t == t) return it->T;
  const PoseSample& b = *it;
  const PoseSample& a = *(it - 1);
  const double s = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(a.T.linear()).slerp(s, Eigen::Quaterniond(b.T.linear())).toRotationMatrix();
  T.translation() = (1 - s) * a.T.translation() + s * b.T.translation();
  return T;
}

std::optional<Eigen::Matrix3d> integrate_gyro(const std::vector<ImuSample>& imu, const Eigen::Matrix3d& R_body_imu,
                                              Timestamp t0, Timestamp t1) {
  if (imu.size() < 2 || t0 < imu.front().t || t1 > imu.back().t || t1 < t0) return std::nullopt;
  const auto rate_at = [&](Timestamp t) {  // linear between samples
    auto it = std::lower_bound(imu.begin(), imu.end(), t, [](const ImuSample& s, Timestamp v) { return s.t < v; });
    if (it == imu.begin()) return it->gyro;
    const ImuSample& b = *it;
    const ImuSample& a = *(it - 1);
    const double s = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
    return Eigen::Vector3d((1 - s) * a.gyro + s * b.gyro);
  };
  // Steps at every sample inside (t0, t1), plus the two ends.
  const auto after = [](Timestamp v, const ImuSample& s) { return v < s.t; };
  std::vector<Timestamp> ts{t0};
  for (auto it = std::upper_bound(imu.begin(), imu.end(), t0, after); it != imu.end() && it->t < t1; ++it)
    ts.push_back(it->t);
  ts.push_back(t1);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // imu0 <- imu(t)
  for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
    const double dt = (ts[k + 1] - ts[k]) * 1e-9;
    const Eigen::Vector3d w = 0.5 * (rate_at(ts[k]) + rate_at(ts[k + 1])) * dt;
    R = R * exp_rotation(w);
  }
  return R_body_imu * R * R_body_imu.transpose();  // body0 <- body1
}

Eigen::Isometry3d scale_motion(const Eigen::Isometry3d& T, double s) {
  const Eigen::AngleAxisd aa(T.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(aa.angle() * s, aa.axis()).toRotationMatrix();
  out.translation() = T.translation() * s;
  return out;
}

std::optional<Eigen::Vector3d> gravity_up(const std::vector<ImuSample>& imu, const Eigen::Matrix3d& R_body_imu,
                                          const std::vector<PoseSample>& odometry, Timestamp t, Timestamp dt) {
  const auto before = interpolate_pose(odometry, t - dt), now = interpolate_pose(odometry, t),
             after = interpolate_pose(odometry, t + dt);
  if (!before || !now || !after || dt <= 0) return std::nullopt;
  const auto first =
      std::lower_bound(imu.begin(), imu.end(), t - dt / 2, [](const ImuSample& s, Timestamp v) { return s.t < v; });
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto it = first; it != imu.end() && it->t <= t + dt / 2; ++it, ++n) f += it->accel;
  if (n == 0 || first == imu.begin() || imu.back().t < t + dt / 2) return std::nullopt;
  // The mean acceleration over [t - dt/2, t + dt/2]: the change of the mean
  // velocities over the halves' neighbouring frames.
  const double s = dt * 1e-9;
  const Eigen::Vector3d a_odom = (after->translation() - 2 * now->translation() + before->translation()) / (s * s);
  const Eigen::Vector3d up = R_body_imu * f / n - now->linear().transpose() * a_odom;
  if (std::abs(up.norm() - kGravity) > 0.5 * kGravity) return std::nullopt;
  return up.normalized();
}

MotionPrior completed_prior(const std::optional<MotionPrior>& prior, const Eigen::Isometry3d& last_motion,
                            double last_dt, double dt) {
  const Eigen::Isometry3d constant_velocity =
      last_dt > 0 ? scale_motion(last_motion, dt / last_dt) : Eigen::Isometry3d::Identity();
  MotionPrior p = prior.value_or(MotionPrior{});
  if (p.source == MotionPrior::Source::constant_velocity) p.T_new_current = constant_velocity;
  if (p.source == MotionPrior::Source::gyro) p.T_new_current.translation() = constant_velocity.translation();
  return p;
}

MotionPriorSource::MotionPriorSource(const Eigen::Isometry3d& T_B_C, const Eigen::Isometry3d& imu_T_BS,
                                     const StreamParams& params, Reporter report)
    : T_B_C_(T_B_C), T_C_B_(T_B_C.inverse()), R_body_imu_(imu_T_BS.linear()), params_(params), report_(std::move(report)) {}

namespace {
constexpr int kReportedPerStream = 20;  // then only counted: a driver gone wrong must not flood the log
Timestamp nanoseconds(double s) { return static_cast<Timestamp>(std::llround(s * 1e9)); }
std::string seconds(Timestamp ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", ns * 1e-9);
  return text;
}
}  // namespace

void MotionPriorSource::say(StreamCounts& counts, const std::string& message) const {
  const int said = counts.reordered + counts.dropped + counts.gaps;
  if (said <= kReportedPerStream) report_.warning(message);
  if (said == kReportedPerStream) report_.warning("further late, dropped or missing samples are counted, not reported");
}

template <class Sample>
bool MotionPriorSource::add(std::vector<Sample>& samples, const Sample& sample, StreamCounts& counts, const char* stream,
                            double max_gap_s) {
  const auto at = std::lower_bound(samples.begin(), samples.end(), sample.t, [](const Sample& s, Timestamp v) { return s.t < v; });
  const std::string when = std::string(stream) + " sample at " + std::to_string(sample.t);
  if (at != samples.end()) {
    const Timestamp late = samples.back().t - sample.t;
    if (at->t == sample.t) {
      ++counts.dropped;
      say(counts, when + ": dropped, a sample of that time is already held");
      return false;
    }
    if (late > nanoseconds(params_.late_window_s)) {
      ++counts.dropped;
      say(counts, when + ": dropped, " + seconds(late) + " late (the window is " + seconds(nanoseconds(params_.late_window_s)) + ")");
      return false;
    }
    ++counts.reordered;
    say(counts, when + ": " + seconds(late) + " late, put in its place");
  } else if (!samples.empty() && sample.t - samples.back().t > nanoseconds(max_gap_s)) {
    ++counts.gaps;
    say(counts, std::string(stream) + ": no sample for " + seconds(sample.t - samples.back().t) + " (" +
                    std::to_string(samples.back().t) + " to " + std::to_string(sample.t) + "): no prior spans the gap");
  }
  samples.insert(at, sample);
  ++counts.kept;
  // Forgotten in batches: the vector moves once per half history, not per sample.
  const Timestamp oldest = samples.back().t - nanoseconds(params_.history_s);
  if (samples.front().t < oldest - nanoseconds(params_.history_s / 2))
    samples.erase(samples.begin(), std::lower_bound(samples.begin(), samples.end(), oldest,
                                                    [](const Sample& s, Timestamp v) { return s.t < v; }));
  return true;
}

bool MotionPriorSource::add_imu(const ImuSample& sample) {
  return add(imu_, sample, imu_counts_, "imu0", params_.imu_max_gap_s);
}
bool MotionPriorSource::add_odometry(const PoseSample& sample) {
  return add(odometry_, sample, odometry_counts_, "odom0", params_.odometry_max_gap_s);
}

template <class Sample>
Timestamp widest_step(const std::vector<Sample>& samples, Timestamp t0, Timestamp t1) {
  if (samples.size() < 2) return 0;
  const auto before = [](const Sample& s, Timestamp v) { return s.t < v; };
  auto first = std::lower_bound(samples.begin(), samples.end(), t0, before);
  if (first != samples.begin()) --first;
  auto last = std::lower_bound(samples.begin(), samples.end(), t1, before);
  if (last == samples.end()) --last;
  Timestamp widest = 0;
  for (auto it = first; it < last; ++it) widest = std::max(widest, (it + 1)->t - it->t);
  return widest;
}
template Timestamp widest_step(const std::vector<ImuSample>&, Timestamp, Timestamp);
template Timestamp widest_step(const std::vector<PoseSample>&, Timestamp, Timestamp);

bool MotionPriorSource::covers(Timestamp t) const {
  return (imu_.empty() || imu_.back().t >= t) && (odometry_.empty() || odometry_.back().t >= t);
}

MotionPrior MotionPriorSource::between(Timestamp current, Timestamp next) const {
  MotionPrior p;
  // A stream with a gap in [from, to] gives nothing over it. The motion
  // spans [current, next]; the up direction looks a step either side of current.
  const Timestamp dt = next - current;
  static const std::vector<PoseSample> no_poses;
  static const std::vector<ImuSample> no_imu;
  const auto odometry_over = [&](Timestamp from, Timestamp to) -> const std::vector<PoseSample>& {
    return widest_step(odometry_, from, to) <= nanoseconds(params_.odometry_max_gap_s) ? odometry_ : no_poses;
  };
  const auto imu_over = [&](Timestamp from, Timestamp to) -> const std::vector<ImuSample>& {
    return widest_step(imu_, from, to) <= nanoseconds(params_.imu_max_gap_s) ? imu_ : no_imu;
  };
  const std::vector<PoseSample>& odometry = odometry_over(current, next);
  const auto o0 = interpolate_pose(odometry, current), o1 = interpolate_pose(odometry, next);
  const auto R_gyro = integrate_gyro(imu_over(current, next), R_body_imu_, current, next);
  if (const auto up = gravity_up(imu_over(current - dt, next), R_body_imu_, odometry_over(current - dt, next), current, dt))
    p.up_current = T_C_B_.linear() * *up;
  if (o0 && o1) {
    Eigen::Isometry3d T_b0_b1 = o0->inverse() * *o1;
    // A wheeled robot's odometry is planar (or its pitch and roll smoothed by a
    // filter); the gyro sees every axis at its own rate: it gives the rotation.
    if (R_gyro) T_b0_b1.linear() = *R_gyro;
    p.gyro = R_gyro.has_value();
    // Camera 1 <- camera 0: C1 <- B1 <- B0 <- C0.
    p.T_new_current = T_C_B_ * T_b0_b1.inverse() * T_B_C_;
    p.source = MotionPrior::Source::odometry;
    return p;
  }
  if (R_gyro) {
    const Eigen::Matrix3d R_c0_c1 = T_C_B_.linear() * *R_gyro * T_B_C_.linear();
    p.T_new_current.linear() = R_c0_c1.transpose();
    p.source = MotionPrior::Source::gyro;
    p.gyro = true;
  }
  return p;
}

}  // namespace thinobs
