#pragma once
// The robot's other sensors along a trajectory: an IMU consistent with the
// poses, wheel odometry that drifts, and a ring of sonars that see large
// surfaces only.
#include <cstdint>
#include <vector>

#include "host/types.hpp"
#include "tools/synth/scene.hpp"
#include "tools/synth/trajectory.hpp"

namespace thinobs::synth {

struct ImuNoise {
  bool enabled = true;
  ImuSensor sensor;  // densities (EuRoC's ADIS16448 figures) and rate
  double gyro_bias_sigma = 0.003, accel_bias_sigma = 0.05;  // initial bias spread
  ImuNoise();
};

// t0: the timestamp of trajectory time 0. Samples from time 0 to t_end seconds.
std::vector<ImuSample> simulate_imu(const Trajectory& path, const ImuNoise& noise, double t_end, Timestamp t0,
                                    std::uint64_t seed, std::vector<GroundTruthState>* truth);

// T_odom_body at rate_hz: planar, from wheel speed with a scale error and a
// gyro yaw rate with a bias, both with noise; starts at the identity.
std::vector<PoseSample> simulate_odometry(const Trajectory& path, double rate_hz, double t_end, Timestamp t0,
                                          std::uint64_t seed);

SonarRing default_sonar_ring();
// The exact range of sonar i along its beam to the nearest large surface, NaN beyond max_range.
double sonar_range(const Scene& scene, const Eigen::Isometry3d& T_world_body, const SonarRing& ring, int i);
// Readings from t_start to t_end seconds (t_start may be negative so that the
// first frame already has a full window), 1 cm noise.
std::vector<SonarReading> simulate_sonar(const Scene& scene, const Trajectory& path, const SonarRing& ring, double t_start,
                                         double t_end, Timestamp t0, std::uint64_t seed);

inline Timestamp to_timestamp(Timestamp t0, double seconds) { return t0 + static_cast<Timestamp>(std::llround(seconds * 1e9)); }

}  // namespace thinobs::synth
