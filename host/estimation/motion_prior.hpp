#pragma once
// The motion prior between two frames, in the rectified left camera frame, as
// the tracker starts from it (paper Eq. 2: w0, v0). The paper's convention:
// a point p_c of the current frame is p_n = R p_c + v in the new frame.
//
// Sources, best first: odom0 (metric, through T_BS) with its rotation from the
// gyro of imu0 where there is one (wheel odometry is planar, the gyro sees the
// pitch and roll of a shaking robot), else the gyro for the rotation only,
// else nothing. The detector, which remembers the motion it tracked, fills in
// what is missing by constant velocity.
#include <optional>
#include <vector>

#include "host/types.hpp"

namespace thinobs {

// The pose at time t by linear / spherical interpolation; nullopt outside the samples.
std::optional<Eigen::Isometry3d> interpolate_pose(const std::vector<PoseSample>& poses, Timestamp t);

// The rotation of the body from t0 to t1 (R_b0_b1) from the gyro, midpoint rule;
// nullopt where the IMU does not cover [t0, t1].
std::optional<Eigen::Matrix3d> integrate_gyro(const std::vector<ImuSample>& imu, const Eigen::Matrix3d& R_body_imu,
                                              Timestamp t0, Timestamp t1);

// A rotation as its rotation vector (axis times angle) and back.
inline Eigen::Vector3d log_rotation(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}
inline Eigen::Matrix3d exp_rotation(const Eigen::Vector3d& w) {
  const double a = w.norm();
  return a > 0 ? Eigen::AngleAxisd(a, w / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

// The motion T scaled to a step s times as long (constant velocity): rotation angle and translation times s.
Eigen::Isometry3d scale_motion(const Eigen::Isometry3d& T, double s);

struct MotionPrior {
  enum class Source {
    odometry,          // the whole motion (rotation from the gyro where there is one)
    gyro,              // the rotation; the translation is to be filled in
    constant_velocity  // nothing measured: all of it is to be filled in
  };
  Source source = Source::constant_velocity;
  Eigen::Isometry3d T_new_current = Eigen::Isometry3d::Identity();  // p_new = T * p_current
  // Its rotation is the gyro's: integrated rates, whose bias is a steady
  // drift frame after frame (the detector estimates it and takes it out).
  bool gyro = false;
  // rad: its rotation's noise where it is known better than TrackerParams'
  // prior_rotation_sigma (a gyro's, its bias taken out: GyroBias); 0: not.
  double rotation_sigma = 0;
  // The up direction (against gravity) at the current frame, in its camera
  // frame: the accelerometer's mean specific force over the frame's time
  // around it, less the acceleration odometry measured (a robot's speeding up
  // tilts the specific force by a / g: 10 mrad at 0.1 m/s^2). Absent without
  // both, or where it is not gravity's size.
  std::optional<Eigen::Vector3d> up_current;
  bool metric() const { return source == Source::odometry; }
};

// The up direction in the body frame at t: imu0's mean specific force over
// [t - dt/2, t + dt/2] less odometry's acceleration over the same time (its
// positions at t - dt, t and t + dt); nullopt where either does not cover it
// or the rest is not within half of gravity (a vertical jolt changes its size,
// not its direction; a specific force in g, or a falling robot, is not gravity).
std::optional<Eigen::Vector3d> gravity_up(const std::vector<ImuSample>& imu, const Eigen::Matrix3d& R_body_imu,
                                          const std::vector<PoseSample>& odometry, Timestamp t, Timestamp dt);

// The prior with what it does not measure taken from constant velocity: the
// previous step's motion (over last_dt seconds; 0: none yet) scaled to this
// step's dt. All of it without a prior, the translation of a gyro-only one.
MotionPrior completed_prior(const std::optional<MotionPrior>& prior, const Eigen::Isometry3d& last_motion,
                            double last_dt, double dt);

class MotionPriorSource {
 public:
  // T_B_C: body <- rectified left camera; imu_T_BS: body <- IMU sensor.
  MotionPriorSource(const Eigen::Isometry3d& T_B_C, std::vector<PoseSample> odometry, std::vector<ImuSample> imu,
                    const Eigen::Isometry3d& imu_T_BS);

  MotionPrior between(Timestamp current, Timestamp next) const;
  bool has_odometry() const { return !odometry_.empty(); }

 private:
  Eigen::Isometry3d T_B_C_, T_C_B_;
  std::vector<PoseSample> odometry_;
  std::vector<ImuSample> imu_;
  Eigen::Matrix3d R_body_imu_;
};

}  // namespace thinobs
