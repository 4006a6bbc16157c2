// thinobs's types as ROS 1 messages and back (tools/ros/messages.hpp): what
// the bag tools write is what the node reads.
#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include "host/report.hpp"
#include "tools/ros/messages.hpp"

namespace thinobs::ros1 {
namespace {

SonarRing nine_sonars() {
  SonarRing ring;
  ring.yaw_deg = {0, 40, 80, 120, 160, -160, -120, -80, -40};
  ring.ring_radius = 0.17, ring.height = 0.4, ring.max_range = 5;
  return ring;
}

TEST(RosMessages, TheSonarRingComesBackFromItsPoses) {
  const SonarRing ring = nine_sonars();
  std::string problem;
  const std::optional<SonarRing> back = ring_from_poses(sonar_poses(ring), ring.max_range, problem);
  ASSERT_TRUE(back) << problem;
  ASSERT_EQ(back->count(), ring.count());
  for (int i = 0; i < ring.count(); ++i) EXPECT_NEAR(back->yaw_deg[i], ring.yaw_deg[i], 1e-12) << "sonar " << i;
  EXPECT_NEAR(back->ring_radius, ring.ring_radius, 1e-15);
  EXPECT_NEAR(back->height, ring.height, 1e-15);
  EXPECT_EQ(back->max_range, ring.max_range);
}

TEST(RosMessages, ASonarOffTheRingOrTiltedIsRefusedByName) {
  std::vector<Eigen::Isometry3d> poses = sonar_poses(nine_sonars());
  poses[4].translation().z() += 0.05;
  std::string problem;
  EXPECT_FALSE(ring_from_poses(poses, 5, problem));
  EXPECT_NE(problem.find("sonar 4 is"), std::string::npos) << problem;
  poses = sonar_poses(nine_sonars());
  poses[2].linear() = poses[2].linear() * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_FALSE(ring_from_poses(poses, 5, problem));
  EXPECT_NE(problem.find("not level"), std::string::npos) << problem;
}

TEST(RosMessages, ARangeWithoutEchoIsInfinite) {
  const SonarRing ring = nine_sonars();
  SonarReading r;
  r.t = 123456789;
  r.range_m.assign(9, 1.25);
  r.range_m[3] = kNaN;
  const sensor_msgs::Range echo = range_message(ring, r, 2, "sonar0_2"), none = range_message(ring, r, 3, "sonar0_3");
  EXPECT_EQ(echo.range, 1.25f);
  EXPECT_EQ(echo.max_range, 5.0f);
  EXPECT_EQ(echo.header.frame_id, "sonar0_2");
  EXPECT_EQ(nanoseconds(echo.header.stamp), r.t);
  EXPECT_TRUE(std::isinf(none.range) && none.range > 0);  // REP 117
}

TEST(RosMessages, ImuAndOdometryComeBack) {
  const ImuSample s{1000000000123456789, Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.5, 9.81, -0.25)};
  const ImuSample s2 = imu_sample(imu_message(s, "imu0"));
  EXPECT_EQ(s2.t, s.t);
  EXPECT_EQ(s2.gyro, s.gyro);
  EXPECT_EQ(s2.accel, s.accel);

  PoseSample p;
  p.t = 1000000000050000000;
  p.T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  p.T.translation() = Eigen::Vector3d(1.5, -2, 0.25);
  const std::optional<PoseSample> p2 = pose_sample(odometry_message(p, "odom", "body"));
  ASSERT_TRUE(p2);
  EXPECT_EQ(p2->t, p.t);
  EXPECT_TRUE(p2->T.isApprox(p.T, 1e-14));
  nav_msgs::Odometry bad = odometry_message(p, "odom", "body");
  bad.pose.pose.orientation.w = 0, bad.pose.pose.orientation.x = 0, bad.pose.pose.orientation.y = 0, bad.pose.pose.orientation.z = 0;
  EXPECT_FALSE(pose_sample(bad));
}

TEST(RosMessages, ImagesAsGrey) {
  cv::Mat1b grey(4, 6);
  cv::randu(grey, 0, 256);
  const sensor_msgs::Image mono = image_message(grey, 42, "cam0");
  EXPECT_EQ(mono.encoding, "mono8");
  EXPECT_EQ(cv::norm(grey_image(mono, "x"), grey, cv::NORM_INF), 0);
  cv::Mat3b colour(4, 6, cv::Vec3b(10, 200, 30));
  const cv::Mat1b converted = grey_image(image_message(colour, 42, "cam0"), "x");
  EXPECT_EQ(converted(0, 0), cv::saturate_cast<uchar>(0.114 * 10 + 0.587 * 200 + 0.299 * 30));
  sensor_msgs::Image short_image = mono;
  short_image.data.resize(short_image.data.size() - 1);
  try {
    grey_image(short_image, "cam0 image at 42");
    FAIL() << "a short image was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cam0 image at 42: 23 bytes for 6x4"), std::string::npos) << e.what();
  }
  sensor_msgs::Image depth = mono;
  depth.encoding = "32FC1";
  EXPECT_THROW(grey_image(depth, "x"), InputError);
}

TEST(RosMessages, CloudsHoldEveryPointAndItsLabel) {
  std::vector<CloudPoint> points(3);
  for (int i = 0; i < 3; ++i) points[i].x = float(i), points[i].z = 1.5f + float(i), points[i].sigma = 0.01f * float(i + 1);
  points[1].obstacle = true;
  const sensor_msgs::PointCloud2 all = cloud_message(points, 7, "cam0_rect", true);
  EXPECT_EQ(all.width, 3u);
  EXPECT_EQ(all.height, 1u);
  EXPECT_EQ(all.header.frame_id, "cam0_rect");
  ASSERT_EQ(all.fields.size(), 5u);
  sensor_msgs::PointCloud2ConstIterator<float> z(all, "z"), sigma(all, "sigma");
  sensor_msgs::PointCloud2ConstIterator<std::uint8_t> obstacle(all, "obstacle");
  for (int i = 0; i < 3; ++i, ++z, ++sigma, ++obstacle) {
    EXPECT_EQ(*z, points[i].z);
    EXPECT_EQ(*sigma, points[i].sigma);
    EXPECT_EQ(*obstacle, i == 1 ? 1 : 0);
  }
  EXPECT_EQ(cloud_message(points, 7, "cam0_rect", false).fields.size(), 4u);
}

}  // namespace
}  // namespace thinobs::ros1
