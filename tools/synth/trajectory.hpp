#pragma once
// The robot's motion: forward driving with a varying speed, gentle turns and
// vibration, as smooth analytic functions of time, so that poses, velocities,
// accelerations and angular rates (and thus the IMU) agree exactly.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace thinobs::synth {

// A change of the driving, at a time of the run: a stop, a turn on the spot
// (the speed goes to zero, the heading turns by yaw_deg, the speed comes back)
// or a stretch driven backwards. The speed ramps over ramp_s at each end with
// a smooth step whose first and second derivatives vanish there, so that the
// accelerations and the IMU stay consistent with the poses. Vibration and
// bobbing fade with the speed on a stop or a turn: a robot at rest does not shake.
struct MotionEvent {
  enum class Kind { stop, turn, reverse };
  Kind kind = Kind::stop;
  double start_s = 0, duration_s = 2;  // the whole event, ramps included
  double yaw_deg = 0;                  // turn: the heading's change
  double ramp_s = 0.5;
};

struct TrajectoryParams {
  double speed = 0.5;            // mean forward speed [m/s]
  double speed_variation = 0.1;  // relative amplitude of the speed's swing
  double turn_amplitude_deg = 3, turn_period_s = 5;  // weaving
  double curve_deg_s = 0;        // constant yaw rate of a bend
  double vibration_deg = 0.25, vibration_hz = 6;     // roll and pitch shake
  double bob_m = 0.001;          // vertical shake
  double duration_s = 3;
  std::uint64_t seed = 1;        // phases of the oscillations
  std::vector<MotionEvent> events;  // in time order, not overlapping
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
  // The events' effect at t: the speed's factor (1 driving, 0 stopped, -1
  // backwards) with its derivative; the driving time (its derivative is the
  // speed's factor), which the steering runs on; the shake's factor with two
  // derivatives; the heading turned on the spot so far, with its rate.
  struct Envelope {
    double speed = 1, dspeed = 0;
    double driving_time = 0;
    double shake = 1, dshake = 0, ddshake = 0;
    double turned = 0, dturned = 0;
  };
  Envelope envelope(double t) const;
  Angles angles(double t) const;
  double z(double t, int derivative) const;
  Eigen::Vector2d planar_position(double t) const;

  TrajectoryParams p_;
  double phase_[8];
  double t0_ = -0.5, dt_ = 1e-4;  // the integrated planar path covers [t0, duration + 0.5]
  std::vector<Eigen::Vector2d> xy_;
};

}  // namespace thinobs::synth
