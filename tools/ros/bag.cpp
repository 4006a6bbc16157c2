#include "tools/ros/bag.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>

#include <map>
#include <opencv2/imgcodecs.hpp>

#include "host/io/csv.hpp"
#include "host/report.hpp"

namespace thinobs::ros1 {
namespace fs = std::filesystem;

namespace {

ros::Time stamp(Timestamp t) {
  ros::Time s;
  s.fromNSec(static_cast<std::uint64_t>(t));
  return s;
}

sensor_msgs::Image image_message(const fs::path& file, Timestamp t, const std::string& frame) {
  const cv::Mat grey = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) throw InputError::at(file, 0, "cannot be read");
  sensor_msgs::Image m;
  m.header.stamp = stamp(t);
  m.header.frame_id = frame;
  m.height = static_cast<std::uint32_t>(grey.rows), m.width = static_cast<std::uint32_t>(grey.cols);
  m.encoding = "mono8";
  m.step = m.width;
  m.data.resize(m.step * m.height);
  for (int y = 0; y < grey.rows; ++y) std::copy(grey.ptr(y), grey.ptr(y) + grey.cols, m.data.begin() + y * m.step);
  return m;
}

void set_pose(geometry_msgs::Pose& out, const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  out.position.x = T.translation().x(), out.position.y = T.translation().y(), out.position.z = T.translation().z();
  out.orientation.w = q.w(), out.orientation.x = q.x(), out.orientation.y = q.y(), out.orientation.z = q.z();
}

}  // namespace

int export_bag(const Sequence& seq, const fs::path& file, const BagTopics& topics) {
  rosbag::Bag bag;
  try {
    bag.open(file.string(), rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw InputError::at(file, 0, std::string("cannot write the bag: ") + e.what());
  }
  int written = 0;
  const fs::path mav = seq.dir() / "mav0";
  for (const auto& e : csv::read_image_list(mav / "cam0" / "data.csv", {})) {
    bag.write(topics.left, stamp(e.t), image_message(mav / "cam0" / "data" / e.filename, e.t, "cam0"));
    ++written;
  }
  if (seq.stereo())
    for (const auto& e : csv::read_image_list(mav / "cam1" / "data.csv", {})) {
      bag.write(topics.right, stamp(e.t), image_message(mav / "cam1" / "data" / e.filename, e.t, "cam1"));
      ++written;
    }
  for (const ImuSample& s : seq.imu()) {
    sensor_msgs::Imu m;
    m.header.stamp = stamp(s.t);
    m.header.frame_id = "imu0";
    m.orientation_covariance[0] = -1;  // REP 145: no orientation
    m.angular_velocity.x = s.gyro.x(), m.angular_velocity.y = s.gyro.y(), m.angular_velocity.z = s.gyro.z();
    m.linear_acceleration.x = s.accel.x(), m.linear_acceleration.y = s.accel.y(), m.linear_acceleration.z = s.accel.z();
    bag.write(topics.imu, m.header.stamp, m);
    ++written;
  }
  for (const PoseSample& p : seq.odometry()) {
    nav_msgs::Odometry m;
    m.header.stamp = stamp(p.t);
    m.header.frame_id = "odom";
    m.child_frame_id = "body";
    set_pose(m.pose.pose, p.T);
    bag.write(topics.odometry, m.header.stamp, m);
    ++written;
  }
  for (const GroundTruthState& g : seq.ground_truth()) {
    geometry_msgs::PoseStamped m;
    m.header.stamp = stamp(g.t);
    m.header.frame_id = "world";
    set_pose(m.pose, g.T_world_body);
    bag.write(topics.ground_truth, m.header.stamp, m);
    ++written;
  }
  bag.close();
  return written;
}

int import_bag(const fs::path& file, const fs::path& out, const BagTopics& topics, const fs::path& sensors,
               const Reporter& report) {
  rosbag::Bag bag;
  try {
    bag.open(file.string(), rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw InputError::at(file, 0, std::string("not a readable ROS bag: ") + e.what());
  }
  const fs::path mav = out / "mav0";
  std::map<std::string, std::unique_ptr<csv::Writer>> lists;  // per camera folder
  std::unique_ptr<csv::Writer> imu, odometry;
  std::map<std::string, int> images;
  const auto camera = [&](const std::string& name, const sensor_msgs::Image& m) {
    const std::string what = name + " image at " + std::to_string(m.header.stamp.toNSec());
    if (m.encoding != "mono8" && m.encoding != "8UC1") throw InputError::at(file, 0, what + ": encoding " + m.encoding + " (mono8 expected)");
    if (m.width == 0 || m.height == 0 || m.step < m.width || m.data.size() < std::size_t{m.step} * m.height)
      throw InputError::at(file, 0, what + ": " + std::to_string(m.data.size()) + " bytes for " + std::to_string(m.width) + "x" +
                                        std::to_string(m.height) + " (step " + std::to_string(m.step) + ")");
    if (!lists.count(name)) {
      fs::create_directories(mav / name / "data");
      lists[name] = std::make_unique<csv::Writer>(mav / name / "data.csv", "#timestamp [ns],filename");
    }
    const cv::Mat grey(static_cast<int>(m.height), static_cast<int>(m.width), CV_8U, const_cast<std::uint8_t*>(m.data.data()), m.step);
    const std::string t = std::to_string(m.header.stamp.toNSec());
    if (!cv::imwrite((mav / name / "data" / (t + ".png")).string(), grey))
      throw InputError::at(mav / name / "data" / (t + ".png"), 0, "cannot write");
    *lists[name] << t + "," + t + ".png";
    ++images[name];
  };
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    const std::string& topic = m.getTopic();
    if (topic == topics.left || topic == topics.right) {
      if (const auto image = m.instantiate<sensor_msgs::Image>()) camera(topic == topics.left ? "cam0" : "cam1", *image);
    } else if (topic == topics.imu) {
      if (const auto s = m.instantiate<sensor_msgs::Imu>()) {
        if (!imu) {
          fs::create_directories(mav / "imu0");
          imu = std::make_unique<csv::Writer>(mav / "imu0" / "data.csv", csv::kImuHeader);
        }
        const Eigen::Vector3d w(s->angular_velocity.x, s->angular_velocity.y, s->angular_velocity.z);
        const Eigen::Vector3d a(s->linear_acceleration.x, s->linear_acceleration.y, s->linear_acceleration.z);
        *imu << std::to_string(s->header.stamp.toNSec()) + csv::Writer::fields(w) + csv::Writer::fields(a);
      }
    } else if (topic == topics.odometry) {
      if (const auto o = m.instantiate<nav_msgs::Odometry>()) {
        if (!odometry) {
          fs::create_directories(mav / "odom0");
          odometry = std::make_unique<csv::Writer>(mav / "odom0" / "data.csv", csv::kPoseHeader);
        }
        const geometry_msgs::Pose& p = o->pose.pose;  // as the message holds it: no round trip through a matrix
        *odometry << std::to_string(o->header.stamp.toNSec()) +
                         csv::Writer::fields(Eigen::Vector3d(p.position.x, p.position.y, p.position.z)) + "," +
                         csv::Writer::number(p.orientation.w) + csv::Writer::fields(Eigen::Vector3d(p.orientation.x, p.orientation.y, p.orientation.z));
      }
    }
  }
  if (!images.count("cam0")) throw InputError::at(file, 0, "no sensor_msgs/Image on " + topics.left);
  if (!sensors.empty()) {
    for (const char* sensor : {"cam0", "cam1", "imu0"}) {
      const fs::path from = sensors / sensor / "sensor.yaml";
      if (fs::exists(from) && fs::exists(mav / sensor)) fs::copy_file(from, mav / sensor / "sensor.yaml", fs::copy_options::overwrite_existing);
    }
  } else {
    report.warning(out.string() + ": no sensor.yaml written (no --sensors): run it with --calib");
  }
  return images["cam0"];
}

}  // namespace thinobs::ros1
