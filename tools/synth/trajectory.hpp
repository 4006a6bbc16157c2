#pragma once
// The robot's motion: forward driving with a varying speed, gentle turns and
// vibration, as smooth analytic functions of time, so that poses, velocities,
// accelerations and angular rates (and thus the IMU) agree exactly.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace thinobs::synth {

struct TrajectoryParams {
  double speed = 0.5;            // mean forward speed [m/s]
  double speed_variation = 0.1;  // relative amplitude of the speed's swing
  double turn_amplitude_deg = 3, turn_period_s = 5;  // weaving
  double curve_deg_s = 0;        // constant yaw rate of a bend
  double vibration_deg = 0.25, vibration_hz = 6;     // roll and pitch shake
  double bob_m = 0.001;          // vertical shake
  double duration_s = 3;
  std::uint64_t seed = 1;        // phases of the oscillations
};

class Trajectory {
 public:
  explicit Trajectory(const TrajectoryParams& p);

  Eigen::Isometry3d T_world_body(double t) const;
  Eigen::Vector3d velocity_world(double t) const;
  Eigen::Vector3d acceleration_world(double t) const;
  Eigen::Vector3d angular_velocity_body(double t) const;
  double yaw_rate(double t) const;  // d(heading)/dt, what a floor robot's gyro fuses
  double speed(double t) const;
  double duration() const { return p_.duration_s; }

 private:
  struct Angles {
    double yaw, pitch, roll, dyaw, dpitch, droll;
  };
  Angles angles(double t) const;
  double z(double t, int derivative) const;
  Eigen::Vector2d planar_position(double t) const;

  TrajectoryParams p_;
  double phase_[8];
  double t0_ = -0.5, dt_ = 1e-4;  // the integrated planar path covers [t0, duration + 0.5]
  std::vector<Eigen::Vector2d> xy_;
};

}  // namespace thinobs::synth
