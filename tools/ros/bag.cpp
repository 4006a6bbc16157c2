#include "tools/ros/bag.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

#include <map>
#include <opencv2/imgcodecs.hpp>

#include "host/io/csv.hpp"
#include "host/report.hpp"
#include "tools/ros/messages.hpp"

namespace thinobs::ros1 {
namespace fs = std::filesystem;

namespace {

sensor_msgs::Image image_file_message(const fs::path& file, Timestamp t, const std::string& frame) {
  const cv::Mat grey = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) throw InputError::at(file, 0, "cannot be read");
  return image_message(grey, t, frame);
}

// The sensors' mountings on the body, latched as tf_static is.
void write_mountings(rosbag::Bag& bag, const Sequence& seq, const BagTopics& topics, const BagFrames& frames, Timestamp t0) {
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(transform_message(seq.left_camera().T_BS, frames.body, frames.left, t0));
  if (seq.stereo()) tf.transforms.push_back(transform_message(seq.right_camera()->T_BS, frames.body, frames.right, t0));
  if (seq.imu_sensor()) tf.transforms.push_back(transform_message(seq.imu_sensor()->T_BS, frames.body, frames.imu, t0));
  if (seq.sonar_ring()) {
    const std::vector<Eigen::Isometry3d> poses = sonar_poses(*seq.sonar_ring());
    for (std::size_t i = 0; i < poses.size(); ++i)
      tf.transforms.push_back(transform_message(poses[i], frames.body, frames.sonar(static_cast<int>(i)), t0));
  }
  // A connection header given to Bag::write replaces rosbag's own: the type's fields go in too.
  auto header = boost::make_shared<ros::M_string>();
  (*header)["type"] = ros::message_traits::DataType<tf2_msgs::TFMessage>::value();
  (*header)["md5sum"] = ros::message_traits::MD5Sum<tf2_msgs::TFMessage>::value();
  (*header)["message_definition"] = ros::message_traits::Definition<tf2_msgs::TFMessage>::value();
  (*header)["callerid"] = "/thinobs_bag_export";
  (*header)["latching"] = "1";
  bag.write(topics.tf_static, stamp(t0), tf, header);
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
  const BagFrames frames;
  // The mountings first, at the earliest time of any stream: a player sends them before anything else.
  Timestamp t0 = seq.timestamp(0);
  if (!seq.imu().empty()) t0 = std::min(t0, seq.imu().front().t);
  if (!seq.odometry().empty()) t0 = std::min(t0, seq.odometry().front().t);
  if (!seq.sonar().empty()) t0 = std::min(t0, seq.sonar().front().t);
  write_mountings(bag, seq, topics, frames, t0);
  ++written;
  const auto camera = [&](const char* name, const PinholeCamera& raw, bool right) {
    const std::string& topic = right ? topics.right : topics.left;
    const std::string& frame = right ? frames.right : frames.left;
    for (const auto& e : csv::read_image_list(mav / name / "data.csv", {})) {
      bag.write(right ? topics.right_info : topics.left_info, stamp(e.t), camera_info_message(raw, seq.geometry(), right, e.t, frame));
      bag.write(topic, stamp(e.t), image_file_message(mav / name / "data" / e.filename, e.t, frame));
      written += 2;
    }
  };
  camera("cam0", seq.left_camera(), false);
  if (seq.stereo()) camera("cam1", *seq.right_camera(), true);
  for (const ImuSample& s : seq.imu()) {
    bag.write(topics.imu, stamp(s.t), imu_message(s, frames.imu));
    ++written;
  }
  for (const PoseSample& p : seq.odometry()) {
    bag.write(topics.odometry, stamp(p.t), odometry_message(p, frames.odometry, frames.body));
    ++written;
  }
  if (seq.sonar_ring())
    for (const SonarReading& r : seq.sonar())
      for (int i = 0; i < seq.sonar_ring()->count(); ++i) {
        bag.write(topics.sonar, stamp(r.t), range_message(*seq.sonar_ring(), r, i, frames.sonar(i)));
        ++written;
      }
  for (const GroundTruthState& g : seq.ground_truth()) {
    geometry_msgs::PoseStamped m;
    m.header.stamp = stamp(g.t);
    m.header.frame_id = frames.world;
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
    const cv::Mat1b grey = grey_image(m, file.string() + ": " + name + " image at " + std::to_string(m.header.stamp.toNSec()));
    if (!lists.count(name)) {
      fs::create_directories(mav / name / "data");
      lists[name] = std::make_unique<csv::Writer>(mav / name / "data.csv", "#timestamp [ns],filename");
    }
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
        const ImuSample sample = imu_sample(*s);
        *imu << std::to_string(sample.t) + csv::Writer::fields(sample.gyro) + csv::Writer::fields(sample.accel);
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
