#pragma once
// The plain data types of the data contract (DATA.md), defined once and used
// by the readers, the writers, the detector, the generator and the evaluator.
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace thinobs {

using Timestamp = std::int64_t;  // nanoseconds
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// m/s^2: the size of gravity, as the generator's IMU feels it and the host expects it.
constexpr double kGravity = 9.81;

// How a camera's lens bends: OpenCV's standard model (EuRoC's
// radial-tangential, Kalibr's radtan) or its fisheye model (Kalibr's and
// TUM-VI's equidistant, Kannala-Brandt).
enum class DistortionModel { radial_tangential, equidistant };

// A pinhole camera as its EuRoC sensor.yaml (or a calibration file) describes it.
struct PinholeCamera {
  int width = 0, height = 0;
  double fu = 0, fv = 0, cu = 0, cv = 0;
  DistortionModel distortion_model = DistortionModel::radial_tangential;
  std::array<double, 4> distortion{0, 0, 0, 0};  // radial-tangential: k1, k2, p1, p2; equidistant: k1..k4
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();  // body <- sensor
  double rate_hz = 0;
};

// The geometry every stage works in: the rectified left view.
// baseline == 0 for a monocular sequence.
struct RectifiedGeometry {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double baseline = 0;  // metres; disparity u = baseline * fx * inverse_depth
  Eigen::Isometry3d T_B_C = Eigen::Isometry3d::Identity();  // body <- rectified left camera

  // B * f of DATA.md's u = B * f * d; a camera without a partner writes the
  // disparity of a 1 m baseline (f * d) so that its results stay readable.
  double disparity_scale() const { return baseline > 0 ? baseline * fx : fx; }
  double disparity_to_depth(double disparity) const { return disparity_scale() / disparity; }
  // Back-projection of pixel (x, y) at depth z into the rectified left camera frame.
  Eigen::Vector3d back_project(double x, double y, double z) const {
    return {(x - cx) * z / fx, (y - cy) * z / fy, z};
  }
  // d(pixel) / dX of the projection of a point X of the camera frame.
  Eigen::Matrix<double, 2, 3> projection_jacobian(const Eigen::Vector3d& X) const {
    Eigen::Matrix<double, 2, 3> J;
    J << fx / X.z(), 0, -fx * X.x() / (X.z() * X.z()), 0, fy / X.z(), -fy * X.y() / (X.z() * X.z());
    return J;
  }
};

struct ImuSample {
  Timestamp t = 0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s, sensor frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2 specific force, sensor frame
};

struct ImuSensor {
  Eigen::Isometry3d T_BS = Eigen::Isometry3d::Identity();
  double rate_hz = 200;
  double gyroscope_noise_density = 0, gyroscope_random_walk = 0;
  double accelerometer_noise_density = 0, accelerometer_random_walk = 0;
};

// A pose with its time: odometry (T_odom_body) or ground truth (T_world_body).
struct PoseSample {
  Timestamp t = 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
};

// One row of EuRoC's state_groundtruth_estimate0.
struct GroundTruthState {
  Timestamp t = 0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
};

// The sonar ring (sonar0/sensor.yaml), all in the body frame.
struct SonarRing {
  std::vector<double> yaw_deg;  // REP-103: counter-clockwise from straight ahead
  double ring_radius = 0, height = 0, max_range = 5, rate_hz = 10;
  int count() const { return static_cast<int>(yaw_deg.size()); }
};

struct SonarReading {
  Timestamp t = 0;
  std::vector<double> range_m;  // one per sonar, NaN = no echo
};

// The obstacle volume S, an axis-aligned box in the left camera frame (metres).
struct Volume {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0, z_min = 0, z_max = 0;
  bool contains(const Eigen::Vector3d& p) const {
    return p.x() >= x_min && p.x() <= x_max && p.y() >= y_min && p.y() <= y_max &&
           p.z() >= z_min && p.z() <= z_max;
  }
  Volume grown(double m) const { return {x_min - m, x_max + m, y_min - m, y_max + m, z_min - m, z_max + m}; }
};

// The volume S of a small ground robot whose camera sits `camera_height` above
// the floor: 0.6 m wide, from 3 cm above the floor to 0.75 m, from 0.25 m to
// 1.5 m ahead. The generator writes it into gt/volume.yaml; it is the
// detector's and the baseline's default.
inline Volume ground_robot_volume(double camera_height = 0.30) {
  return Volume{-0.30, 0.30, -(0.75 - camera_height), camera_height - 0.03, 0.25, 1.5};
}

// One row of gt/frames.csv.
struct GroundTruthFrame {
  Timestamp t = 0;
  bool obstacle_in_volume = false;
  double nearest_obstacle_m = kNaN;
  bool anything_in_volume = false;
  double nearest_anything_m = kNaN;
};

// One row of OUT/frames.csv.
struct ResultFrame {
  Timestamp t = 0;
  bool vision_alarm = false, sonar_alarm = false, alarm = false;
  int n_edges = 0, n_obstacle_edges = 0;
  double nearest_obstacle_m = kNaN;
  double ms = 0;
  bool vision_ok = true;  // false: the frame could not support detection (dark, saturated, frozen, few edges)
};

}  // namespace thinobs
