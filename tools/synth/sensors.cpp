#include "tools/synth/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace thinobs::synth {

using Eigen::Vector3d;

ImuNoise::ImuNoise() {
  sensor.rate_hz = 200;
  sensor.gyroscope_noise_density = 1.6968e-04;
  sensor.gyroscope_random_walk = 1.9393e-05;
  sensor.accelerometer_noise_density = 2.0e-3;
  sensor.accelerometer_random_walk = 3.0e-3;
}

std::vector<ImuSample> simulate_imu(const Trajectory& path, const ImuNoise& noise, double t_end, Timestamp t0,
                                    std::uint64_t seed, std::vector<GroundTruthState>* truth) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0, 1);
  const auto randn3 = [&] { return Vector3d(n01(rng), n01(rng), n01(rng)); };
  const double dt = 1.0 / noise.sensor.rate_hz;
  Vector3d bg = Vector3d::Zero(), ba = Vector3d::Zero();
  if (noise.enabled) bg = noise.gyro_bias_sigma * randn3(), ba = noise.accel_bias_sigma * randn3();
  const Vector3d gravity(0, 0, -kGravity);
  std::vector<ImuSample> out;
  const int n = static_cast<int>(std::floor(t_end / dt + 1e-9)) + 1;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const Eigen::Isometry3d T = path.T_world_body(t);
    ImuSample s;
    s.t = to_timestamp(t0, t);
    s.gyro = path.angular_velocity_body(t) + bg;
    s.accel = T.linear().transpose() * (path.acceleration_world(t) - gravity) + ba;
    if (noise.enabled) {  // discrete white noise: density * sqrt(rate)
      s.gyro += noise.sensor.gyroscope_noise_density / std::sqrt(dt) * randn3();
      s.accel += noise.sensor.accelerometer_noise_density / std::sqrt(dt) * randn3();
    }
    out.push_back(s);
    if (truth) truth->push_back({s.t, T, path.velocity_world(t), bg, ba});
    if (noise.enabled) {  // bias random walk
      bg += noise.sensor.gyroscope_random_walk * std::sqrt(dt) * randn3();
      ba += noise.sensor.accelerometer_random_walk * std::sqrt(dt) * randn3();
    }
  }
  return out;
}

std::vector<PoseSample> simulate_odometry(const Trajectory& path, double rate_hz, double t_end, Timestamp t0,
                                          std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0, 1);
  const double scale_error = 0.015 * n01(rng);      // wheel radius off by about 1.5 %
  const double yaw_bias = 0.002 * n01(rng);         // rad/s, a fused gyro's residual bias
  const double step = 1e-3;                         // integration step [s]
  const int per_sample = static_cast<int>(std::lround(1.0 / (rate_hz * step)));
  double x = 0, y = 0, yaw = 0;
  std::vector<PoseSample> out;
  const int n_steps = static_cast<int>(std::floor(t_end / step + 1e-9));
  for (int k = 0; k <= n_steps; ++k) {
    const double t = k * step;
    if (k % per_sample == 0) {
      PoseSample p;
      p.t = to_timestamp(t0, t);
      p.T.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
      p.T.translation() = Vector3d(x, y, 0);
      out.push_back(p);
    }
    // Encoders read nothing at rest: their noise fades below 5 cm/s.
    const double moving = std::min(1.0, std::abs(path.speed(t)) / 0.05);
    const double v = path.speed(t) * (1 + scale_error) + 0.01 * n01(rng) * moving;
    const double w = path.yaw_rate(t) + yaw_bias + 0.005 * n01(rng);
    x += v * std::cos(yaw) * step;
    y += v * std::sin(yaw) * step;
    yaw += w * step;
  }
  return out;
}

SonarRing default_sonar_ring() {
  SonarRing r;
  for (int i = 0; i < 9; ++i) r.yaw_deg.push_back(40.0 * i);
  r.ring_radius = 0.17;
  r.height = 0.40;
  r.max_range = 5.0;
  r.rate_hz = 10;
  return r;
}

double sonar_range(const Scene& scene, const Eigen::Isometry3d& T_world_body, const SonarRing& ring, int i) {
  const double yaw = ring.yaw_deg[i] * M_PI / 180.0;
  const Vector3d dir_b(std::cos(yaw), std::sin(yaw), 0);
  const Vector3d origin = T_world_body * (Vector3d(0, 0, ring.height) + ring.ring_radius * dir_b);
  const Vector3d dir = T_world_body.linear() * dir_b;
  std::vector<int> large;  // sonars see walls and boxes, not the floor or thin obstacles
  for (int k = 0; k < static_cast<int>(scene.objects.size()); ++k)
    if (scene.objects[k].role == Role::large) large.push_back(k);
  Hit hit;
  if (!scene.trace(origin, dir, hit, &large) || hit.t > ring.max_range) return kNaN;
  return hit.t;
}

std::vector<SonarReading> simulate_sonar(const Scene& scene, const Trajectory& path, const SonarRing& ring, double t_start,
                                         double t_end, Timestamp t0, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, 0.01);
  std::vector<SonarReading> out;
  const double dt = 1.0 / ring.rate_hz;
  const int n = static_cast<int>(std::floor((t_end - t_start) / dt + 1e-9)) + 1;
  for (int k = 0; k < n; ++k) {
    const double t = t_start + k * dt;
    const Eigen::Isometry3d T = path.T_world_body(t);
    SonarReading r{to_timestamp(t0, t), {}};
    for (int i = 0; i < ring.count(); ++i) {
      const double range = sonar_range(scene, T, ring, i);
      r.range_m.push_back(std::isnan(range) ? kNaN : std::max(0.02, range + noise(rng)));
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace thinobs::synth
