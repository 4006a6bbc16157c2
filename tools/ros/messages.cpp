#include "tools/ros/messages.hpp"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "host/report.hpp"

namespace thinobs::ros1 {

ros::Time stamp(Timestamp t) {
  ros::Time s;
  s.fromNSec(static_cast<std::uint64_t>(t));
  return s;
}

sensor_msgs::Image image_message(const cv::Mat& image, Timestamp t, const std::string& frame) {
  sensor_msgs::Image m;
  m.header.stamp = stamp(t);
  m.header.frame_id = frame;
  m.height = static_cast<std::uint32_t>(image.rows), m.width = static_cast<std::uint32_t>(image.cols);
  m.encoding = image.channels() == 3 ? "bgr8" : "mono8";
  m.step = static_cast<std::uint32_t>(image.cols * image.elemSize());
  m.data.resize(std::size_t{m.step} * m.height);
  for (int y = 0; y < image.rows; ++y) std::copy(image.ptr(y), image.ptr(y) + m.step, m.data.begin() + y * m.step);
  return m;
}

cv::Mat1b grey_image(const sensor_msgs::Image& m, const std::string& what) {
  const std::string e = m.encoding;
  const int channels = (e == "mono8" || e == "8UC1") ? 1 : (e == "bgr8" || e == "rgb8") ? 3 : (e == "bgra8" || e == "rgba8") ? 4 : 0;
  if (channels == 0) throw InputError(what + ": encoding " + e + " (mono8, bgr8, rgb8, bgra8 or rgba8 expected)");
  if (m.width == 0 || m.height == 0 || m.step < m.width * channels || m.data.size() < std::size_t{m.step} * m.height)
    throw InputError(what + ": " + std::to_string(m.data.size()) + " bytes for " + std::to_string(m.width) + "x" +
                     std::to_string(m.height) + " " + e + " (step " + std::to_string(m.step) + ")");
  const cv::Mat view(static_cast<int>(m.height), static_cast<int>(m.width), CV_8UC(channels),
                     const_cast<std::uint8_t*>(m.data.data()), m.step);
  if (channels == 1) return view;
  cv::Mat1b grey;
  const bool rgb = e[0] == 'r';
  cv::cvtColor(view, grey, channels == 3 ? (rgb ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY) : (rgb ? cv::COLOR_RGBA2GRAY : cv::COLOR_BGRA2GRAY));
  return grey;
}

sensor_msgs::CameraInfo camera_info_message(const PinholeCamera& raw, const RectifiedGeometry& g, bool right, Timestamp t,
                                            const std::string& frame) {
  sensor_msgs::CameraInfo m;
  m.header.stamp = stamp(t);
  m.header.frame_id = frame;
  m.width = static_cast<std::uint32_t>(raw.width), m.height = static_cast<std::uint32_t>(raw.height);
  m.K = {raw.fu, 0, raw.cu, 0, raw.fv, raw.cv, 0, 0, 1};
  if (raw.distortion_model == DistortionModel::equidistant) {
    m.distortion_model = "equidistant";
    m.D.assign(raw.distortion.begin(), raw.distortion.end());
  } else {
    m.distortion_model = "plumb_bob";
    m.D = {raw.distortion[0], raw.distortion[1], raw.distortion[2], raw.distortion[3], 0};
  }
  // Both rectified cameras look the way the rectified left one does (T_B_C).
  const Eigen::Matrix3d R = g.T_B_C.linear().transpose() * raw.T_BS.linear();
  for (int i = 0; i < 9; ++i) m.R[i] = R(i / 3, i % 3);
  m.P = {g.fx, 0, g.cx, right ? -g.fx * g.baseline : 0, 0, g.fy, g.cy, 0, 0, 0, 1, 0};
  return m;
}

PinholeCamera camera_from_info(const sensor_msgs::CameraInfo& m, const std::string& what) {
  PinholeCamera c;
  c.width = static_cast<int>(m.width), c.height = static_cast<int>(m.height);
  c.fu = m.K[0], c.cu = m.K[2], c.fv = m.K[4], c.cv = m.K[5];
  if (c.width <= 0 || c.height <= 0 || !(c.fu > 0) || !(c.fv > 0))
    throw InputError(what + ": no calibration in it (size " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                     ", fx " + std::to_string(c.fu) + ")");
  const std::string& model = m.distortion_model;
  if (model == "equidistant" || model == "fisheye") {
    c.distortion_model = DistortionModel::equidistant;
    if (m.D.size() != 4) throw InputError(what + ": " + model + " with " + std::to_string(m.D.size()) + " coefficients (4 expected)");
  } else if (model != "plumb_bob" && model != "rational_polynomial" && !(model.empty() && m.D.empty())) {
    throw InputError(what + ": distortion model '" + model + "' (plumb_bob, rational_polynomial with k3..k6 = 0, or equidistant)");
  }
  for (std::size_t i = 0; i < m.D.size(); ++i) {
    if (i < 4) c.distortion[i] = m.D[i];
    else if (m.D[i] != 0) throw InputError(what + ": distortion coefficient " + std::to_string(i) + " is not 0 (k1 k2 p1 p2 only)");
  }
  return c;
}

Eigen::Isometry3d left_from_right(const sensor_msgs::CameraInfo& left, const sensor_msgs::CameraInfo& right) {
  Eigen::Matrix3d R1, R2;
  for (int i = 0; i < 9; ++i) R1(i / 3, i % 3) = left.R[i], R2(i / 3, i % 3) = right.R[i];
  const double baseline = -right.P[3] / right.P[0];
  // x_rect_left = R1 x_left; x_rect_right = R2 x_right = x_rect_left - (B, 0, 0).
  Eigen::Isometry3d T_right_left = Eigen::Isometry3d::Identity();
  T_right_left.linear() = R2.transpose() * R1;
  T_right_left.translation() = -R2.transpose() * Eigen::Vector3d(baseline, 0, 0);
  return T_right_left.inverse();
}

sensor_msgs::Imu imu_message(const ImuSample& s, const std::string& frame) {
  sensor_msgs::Imu m;
  m.header.stamp = stamp(s.t);
  m.header.frame_id = frame;
  m.orientation_covariance[0] = -1;  // REP 145: no orientation
  m.angular_velocity.x = s.gyro.x(), m.angular_velocity.y = s.gyro.y(), m.angular_velocity.z = s.gyro.z();
  m.linear_acceleration.x = s.accel.x(), m.linear_acceleration.y = s.accel.y(), m.linear_acceleration.z = s.accel.z();
  return m;
}

ImuSample imu_sample(const sensor_msgs::Imu& m) {
  return {nanoseconds(m.header.stamp), Eigen::Vector3d(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z),
          Eigen::Vector3d(m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z)};
}

void set_pose(geometry_msgs::Pose& out, const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  out.position.x = T.translation().x(), out.position.y = T.translation().y(), out.position.z = T.translation().z();
  out.orientation.w = q.w(), out.orientation.x = q.x(), out.orientation.y = q.y(), out.orientation.z = q.z();
}

nav_msgs::Odometry odometry_message(const PoseSample& p, const std::string& frame, const std::string& child) {
  nav_msgs::Odometry m;
  m.header.stamp = stamp(p.t);
  m.header.frame_id = frame;
  m.child_frame_id = child;
  set_pose(m.pose.pose, p.T);
  return m;
}

std::optional<PoseSample> pose_sample(const nav_msgs::Odometry& m) {
  const geometry_msgs::Pose& p = m.pose.pose;
  const Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  if (!(q.norm() > 0.5 && q.norm() < 1.5)) return std::nullopt;
  PoseSample s;
  s.t = nanoseconds(m.header.stamp);
  s.T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  s.T.linear() = q.normalized().toRotationMatrix();  // as the odom0 reader does (host/io/csv.cpp)
  return s;
}

Eigen::Isometry3d isometry(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return T;
}

geometry_msgs::TransformStamped transform_message(const Eigen::Isometry3d& T, const std::string& parent,
                                                  const std::string& child, Timestamp t) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp(t);
  m.header.frame_id = parent;
  m.child_frame_id = child;
  const Eigen::Quaterniond q(T.linear());
  m.transform.translation.x = T.translation().x(), m.transform.translation.y = T.translation().y(),
  m.transform.translation.z = T.translation().z();
  m.transform.rotation.w = q.w(), m.transform.rotation.x = q.x(), m.transform.rotation.y = q.y(), m.transform.rotation.z = q.z();
  return m;
}

std::vector<Eigen::Isometry3d> sonar_poses(const SonarRing& ring) {
  std::vector<Eigen::Isometry3d> poses;
  for (double yaw_deg : ring.yaw_deg) {
    const double yaw = yaw_deg * M_PI / 180.0;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(ring.ring_radius * std::cos(yaw), ring.ring_radius * std::sin(yaw), ring.height);
    poses.push_back(T);
  }
  return poses;
}

std::optional<SonarRing> ring_from_poses(const std::vector<Eigen::Isometry3d>& poses, double max_range, std::string& problem) {
  SonarRing ring;
  ring.max_range = max_range;
  for (const Eigen::Isometry3d& T : poses) {
    const Eigen::Vector3d beam = T.linear().col(0);
    if (std::abs(beam.z()) > 0.02) {
      problem = "a sonar's beam is not level (" + std::to_string(std::asin(std::min(1.0, std::abs(beam.z()))) * 180 / M_PI) + " deg)";
      return std::nullopt;
    }
    ring.yaw_deg.push_back(std::atan2(beam.y(), beam.x()) * 180.0 / M_PI);
    ring.ring_radius += T.translation().head<2>().norm() / static_cast<double>(poses.size());
    ring.height += T.translation().z() / static_cast<double>(poses.size());
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double yaw = ring.yaw_deg[i] * M_PI / 180.0;
    const Eigen::Vector3d on_ring(ring.ring_radius * std::cos(yaw), ring.ring_radius * std::sin(yaw), ring.height);
    if ((poses[i].translation() - on_ring).norm() > 0.01) {
      problem = "sonar " + std::to_string(i) + " is " + std::to_string((poses[i].translation() - on_ring).norm()) +
                " m off the ring its neighbours describe (radius " + std::to_string(ring.ring_radius) + " m, height " +
                std::to_string(ring.height) + " m, beam outward)";
      return std::nullopt;
    }
  }
  return ring;
}

sensor_msgs::Range range_message(const SonarRing& ring, const SonarReading& r, int i, const std::string& frame) {
  sensor_msgs::Range m;
  m.header.stamp = stamp(r.t);
  m.header.frame_id = frame;
  m.radiation_type = sensor_msgs::Range::ULTRASOUND;
  m.field_of_view = 0;  // the ring's model has no beam width
  m.min_range = 0;
  m.max_range = static_cast<float>(ring.max_range);
  const double range = r.range_m.at(static_cast<std::size_t>(i));
  m.range = std::isfinite(range) ? static_cast<float>(range) : std::numeric_limits<float>::infinity();
  return m;
}

sensor_msgs::PointCloud2 cloud_message(const std::vector<CloudPoint>& points, Timestamp t, const std::string& frame,
                                       bool with_obstacle) {
  sensor_msgs::PointCloud2 m;
  m.header.stamp = stamp(t);
  m.header.frame_id = frame;
  sensor_msgs::PointCloud2Modifier fields(m);
  if (with_obstacle)
    fields.setPointCloud2Fields(5, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
                                sensor_msgs::PointField::FLOAT32, "sigma", 1, sensor_msgs::PointField::FLOAT32, "obstacle", 1,
                                sensor_msgs::PointField::UINT8);
  else
    fields.setPointCloud2Fields(4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
                                sensor_msgs::PointField::FLOAT32, "sigma", 1, sensor_msgs::PointField::FLOAT32);
  fields.resize(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(m, "x"), y(m, "y"), z(m, "z"), sigma(m, "sigma");
  std::optional<sensor_msgs::PointCloud2Iterator<std::uint8_t>> obstacle;
  if (with_obstacle) obstacle.emplace(m, "obstacle");
  for (const CloudPoint& p : points) {
    *x = p.x, *y = p.y, *z = p.z, *sigma = p.sigma;
    ++x, ++y, ++z, ++sigma;
    if (obstacle) **obstacle = p.obstacle ? 1 : 0, ++*obstacle;
  }
  return m;
}

}  // namespace thinobs::ros1
