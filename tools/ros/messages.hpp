#pragma once
// thinobs's types as ROS 1 messages and back, one definition for the bag
// tools and the node: stamps, images, IMU samples, odometry, the sonar ring's
// poses and its Range readings, edge clouds.
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/Range.h>

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "host/types.hpp"
#include "tools/io/point_cloud.hpp"

namespace thinobs::ros1 {

ros::Time stamp(Timestamp t);
inline Timestamp nanoseconds(const ros::Time& t) { return static_cast<Timestamp>(t.toNSec()); }

// mono8 for one channel, bgr8 for three (the overlay); the pixels are copied.
sensor_msgs::Image image_message(const cv::Mat& image, Timestamp t, const std::string& frame);
// The message's pixels as grey: a view of mono8/8UC1 (no copy), a converted
// copy of bgr8, rgb8, bgra8 or rgba8. Throws InputError naming `what` for
// another encoding or fewer bytes than step x height.
cv::Mat1b grey_image(const sensor_msgs::Image& m, const std::string& what);

// ROS's camera_info of one camera of a rectified pair: K and D of the raw
// camera, R turning it into the rectified one, P projecting in the rectified
// view (P(0,3) = -fx B for the right camera).
sensor_msgs::CameraInfo camera_info_message(const PinholeCamera& raw, const RectifiedGeometry& g, bool right, Timestamp t,
                                            const std::string& frame);
// The raw camera of a camera_info: size, K, D (plumb_bob with k3 = 0, or
// equidistant), T_BS the identity. Throws InputError naming `what`.
PinholeCamera camera_from_info(const sensor_msgs::CameraInfo& m, const std::string& what);
// left <- right of the raw cameras, from the pair's R and P.
Eigen::Isometry3d left_from_right(const sensor_msgs::CameraInfo& left, const sensor_msgs::CameraInfo& right);

sensor_msgs::Imu imu_message(const ImuSample& s, const std::string& frame);
ImuSample imu_sample(const sensor_msgs::Imu& m);

nav_msgs::Odometry odometry_message(const PoseSample& p, const std::string& frame, const std::string& child);
// nullopt when the orientation is not of unit length (within 0.5).
std::optional<PoseSample> pose_sample(const nav_msgs::Odometry& m);

void set_pose(geometry_msgs::Pose& out, const Eigen::Isometry3d& T);
Eigen::Isometry3d isometry(const geometry_msgs::Transform& t);
geometry_msgs::TransformStamped transform_message(const Eigen::Isometry3d& T_parent_child, const std::string& parent,
                                                  const std::string& child, Timestamp t);

// Each sonar of the ring as a frame of the body: at its place on the ring, x
// along its beam (sensor_msgs/Range's convention), z up.
std::vector<Eigen::Isometry3d> sonar_poses(const SonarRing& ring);
// The ring those poses describe: each sonar's yaw, the ring's radius and
// height as their mean. Sets `problem` (and returns nullopt) when a sonar
// is more than 1 cm off the ring or its beam not level.
std::optional<SonarRing> ring_from_poses(const std::vector<Eigen::Isometry3d>& T_B_sonar, double max_range,
                                         std::string& problem);
// Reading `r`'s sonar i as a Range (NaN, no echo, as +inf: REP 117).
sensor_msgs::Range range_message(const SonarRing& ring, const SonarReading& r, int i, const std::string& frame);

// x y z sigma (float32), and obstacle (uint8) when with_obstacle; unordered (height 1).
sensor_msgs::PointCloud2 cloud_message(const std::vector<CloudPoint>& points, Timestamp t, const std::string& frame,
                                       bool with_obstacle);

}  // namespace thinobs::ros1
