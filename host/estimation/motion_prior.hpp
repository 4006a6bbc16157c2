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

#include "host/report.hpp"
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

// How samples that arrive one by one are kept (DetectorConfig::stream).
struct StreamParams {
  // s: a sample up to this much older than the newest of its stream is put
  // in its place (drivers on two threads, a USB burst); an older one is
  // reported and dropped.
  double late_window_s = 0.2;
  double history_s = 30;  // s: samples older than this behind the newest are forgotten
  // s: a wider gap between two samples is reported, and no prior spans it
  // (a gyro integrated over a lost stretch, odometry interpolated over one).
  double imu_max_gap_s = 0.05;
  double odometry_max_gap_s = 0.5;
};

// What a stream did with the samples it was given.
struct StreamCounts {
  int kept = 0;
  int reordered = 0;  // late within the window, put in their place
  int dropped = 0;    // later than the window, or a time already held
  int gaps = 0;       // gaps wider than the stream's maximum
};

// The motion prior from IMU and odometry samples pushed as they arrive,
// each stream kept in time order over the last history_s (bounded memory).
class MotionPriorSource {
 public:
  // T_B_C: body <- rectified left camera; imu_T_BS: body <- IMU sensor.
  // report: late, dropped and missing samples, naming the stream and the time.
  MotionPriorSource(const Eigen::Isometry3d& T_B_C, const Eigen::Isometry3d& imu_T_BS, const StreamParams& params = {},
                    Reporter report = {});

  // Whether the sample was kept.
  bool add_imu(const ImuSample& sample);
  bool add_odometry(const PoseSample& sample);

  // From what has been received: a sample at or after `next` on each stream
  // that has any makes it complete (covers); one that is not there yet gives
  // less (the gyro only, or nothing), as a gap does.
  MotionPrior between(Timestamp current, Timestamp next) const;
  bool covers(Timestamp t) const;
  bool has_odometry() const { return !odometry_.empty(); }
  const StreamCounts& imu_counts() const { return imu_counts_; }
  const StreamCounts& odometry_counts() const { return odometry_counts_; }
  std::size_t samples_held() const { return imu_.size() + odometry_.size(); }

 private:
  template <class Sample>
  bool add(std::vector<Sample>& samples, const Sample& sample, StreamCounts& counts, const char* stream, double max_gap_s);
  void say(StreamCounts& counts, const std::string& message) const;

  Eigen::Isometry3d T_B_C_, T_C_B_;
  Eigen::Matrix3d R_body_imu_;
  StreamParams params_;
  Reporter report_;
  std::vector<PoseSample> odometry_;
  std::vector<ImuSample> imu_;
  StreamCounts imu_counts_, odometry_counts_;
};

// The widest step between consecutive samples that bound [t0, t1] (the one
// before t0 through the one after t1) [ns]; 0 where fewer than two.
template <class Sample>
Timestamp widest_step(const std::vector<Sample>& samples, Timestamp t0, Timestamp t1);

}  // namespace thinobs
