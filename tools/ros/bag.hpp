#pragma once
// Sequences as ROS 1 bags and back (`thinobs bag export|import`): the
// cameras as sensor_msgs/Image (mono8, the stored images unrectified) with
// their sensor_msgs/CameraInfo, imu0
// as sensor_msgs/Imu, odom0 as nav_msgs/Odometry, each sonar's reading as a
// sensor_msgs/Range, the sensors' mountings on /tf_static, the ground truth
// as geometry_msgs/PoseStamped on its own topic. Built when ROS is found
// (THINOBS_WITH_ROS). The node (tools/ros/node.hpp) takes these topics.
#include <filesystem>
#include <string>

#include "host/io/sequence.hpp"

namespace thinobs::ros1 {

struct BagTopics {
  std::string left = "/cam0/image_raw", right = "/cam1/image_raw", imu = "/imu0", odometry = "/odom0";
  std::string left_info = "/cam0/camera_info", right_info = "/cam1/camera_info";
  std::string sonar = "/sonar0", tf_static = "/tf_static";
  std::string ground_truth = "/thinobs/ground_truth";
};

// The frames the exported messages are stamped in.
struct BagFrames {
  std::string body = "body", left = "cam0", right = "cam1", imu = "imu0", odometry = "odom", world = "world";
  std::string sonar(int i) const { return "sonar0_" + std::to_string(i); }
};

// Returns the number of messages written.
int export_bag(const Sequence& sequence, const std::filesystem::path& bag, const BagTopics& topics = {});

// Writes a DATA.md sequence from a bag: cam0/ (and cam1/ where the bag has
// the right topic), imu0/, odom0/ where it has them. sensors: a EuRoC mav0/
// folder whose sensor.yaml files are copied (empty: none; run it with
// --calib). Returns the number of frames written.
int import_bag(const std::filesystem::path& bag, const std::filesystem::path& sequence, const BagTopics& topics,
               const std::filesystem::path& sensors, const Reporter& report);

}  // namespace thinobs::ros1
