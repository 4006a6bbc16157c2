#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fixtures.hpp"
#include "host/estimation/motion_prior.hpp"
#include "host/io/sequence.hpp"

using namespace thinobs;

namespace {

double angle_deg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180 / M_PI; }

using test::truth;

}  // namespace

TEST(MotionPrior, InterpolatesPoses) {
  std::vector<PoseSample> p(2);
  p[0].t = 0;
  p[1].t = 100;
  p[1].T.translation() = Eigen::Vector3d(1, 2, 3);
  p[1].T.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto m = interpolate_pose(p, 25);
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->translation().isApprox(Eigen::Vector3d(0.25, 0.5, 0.75)));
  EXPECT_NEAR(Eigen::AngleAxisd(m->linear()).angle(), 0.1, 1e-12);
  EXPECT_FALSE(interpolate_pose(p, 101));
}

TEST(MotionPrior, OdometryGivesTheMetricCameraMotion) {
  const Sequence s = Sequence::open(test::generated("branch", 41, 320, 240, 3));
  const MotionPriorSource src = test::priors_of(s);
  for (std::size_t i = 0; i + 1 < s.frame_count(); i += 5) {
    const MotionPrior p = src.between(s.timestamp(i), s.timestamp(i + 1));
    ASSERT_EQ(p.source, MotionPrior::Source::odometry);
    EXPECT_TRUE(p.metric());
    EXPECT_TRUE(p.gyro);
    const Eigen::Isometry3d gt = truth(s, s.timestamp(i), s.timestamp(i + 1));
    // Forward along the camera's z: the scene comes closer.
    EXPECT_LT(p.T_new_current.translation().z(), 0);
    // Wheel odometry: a few per cent of the step; the rotation is the gyro's.
    EXPECT_LT((p.T_new_current.translation() - gt.translation()).norm(), 0.06 * gt.translation().norm() + 0.002);
    EXPECT_LT(angle_deg(p.T_new_current.linear().transpose() * gt.linear()), 0.05);
  }
}

TEST(MotionPrior, OdometryAloneIsBlindToTheVibration) {
  const Sequence s = Sequence::open(test::generated("branch", 41, 320, 240, 3));
  const MotionPriorSource src = test::priors_of(s, true, false);
  double worst = 0;
  for (std::size_t i = 0; i + 1 < s.frame_count(); ++i) {
    const MotionPrior p = src.between(s.timestamp(i), s.timestamp(i + 1));
    ASSERT_EQ(p.source, MotionPrior::Source::odometry);
    EXPECT_FALSE(p.gyro);
    const Eigen::Isometry3d gt = truth(s, s.timestamp(i), s.timestamp(i + 1));
    worst = std::max(worst, angle_deg(p.T_new_current.linear().transpose() * gt.linear()));
  }
  // Planar odometry misses the pitch and roll of the vibration: why the gyro gives the rotation.
  EXPECT_GT(worst, 0.1);
  EXPECT_LT(worst, 1.0);
}

TEST(MotionPrior, GyroGivesTheRotationWithoutOdometry) {
  const Sequence s = Sequence::open(test::generated("branch", 41, 320, 240, 3));
  MotionPriorSource src = test::priors_of(s, false, true);
  EXPECT_FALSE(src.has_odometry());
  for (std::size_t i = 0; i + 1 < s.frame_count(); i += 5) {
    const MotionPrior p = src.between(s.timestamp(i), s.timestamp(i + 1));
    ASSERT_EQ(p.source, MotionPrior::Source::gyro);
    EXPECT_FALSE(p.metric());
    EXPECT_TRUE(p.gyro);
    const Eigen::Isometry3d gt = truth(s, s.timestamp(i), s.timestamp(i + 1));
    EXPECT_LT(angle_deg(p.T_new_current.linear().transpose() * gt.linear()), 0.05);
  }
}

TEST(MotionPrior, ConstantVelocityScalesTheLastMotion) {
  // Without odometry or IMU the source measures nothing; the detector scales its last motion.
  const MotionPriorSource src(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  const MotionPrior p = src.between(0, 100'000'000);
  EXPECT_EQ(p.source, MotionPrior::Source::constant_velocity);
  Eigen::Isometry3d last = Eigen::Isometry3d::Identity();
  last.translation() = Eigen::Vector3d(0, 0, -0.02);
  last.linear() = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Isometry3d cv = scale_motion(last, 0.1 / 0.05);  // twice as long a step
  EXPECT_TRUE(cv.translation().isApprox(Eigen::Vector3d(0, 0, -0.04)));
  EXPECT_NEAR(Eigen::AngleAxisd(cv.linear()).angle(), 0.02, 1e-12);
}

TEST(MotionPrior, CompletedPriorTakesWhatItLacksFromTheLastMotion) {
  Eigen::Isometry3d last = Eigen::Isometry3d::Identity();  // over 0.05 s
  last.translation() = Eigen::Vector3d(0, 0, -0.02);
  last.linear() = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Isometry3d twice = scale_motion(last, 2);
  EXPECT_TRUE(completed_prior(std::nullopt, last, 0.05, 0.1).T_new_current.isApprox(twice));
  EXPECT_TRUE(completed_prior(std::nullopt, last, 0, 0.1).T_new_current.isApprox(Eigen::Isometry3d::Identity()));
  MotionPrior gyro;
  gyro.source = MotionPrior::Source::gyro;
  gyro.gyro = true;
  gyro.T_new_current.linear() = Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const MotionPrior g = completed_prior(gyro, last, 0.05, 0.1);
  EXPECT_TRUE(g.T_new_current.linear().isApprox(gyro.T_new_current.linear()));  // the gyro's rotation kept
  EXPECT_TRUE(g.T_new_current.translation().isApprox(twice.translation()));
  MotionPrior odometry = gyro;
  odometry.source = MotionPrior::Source::odometry;
  odometry.T_new_current.translation() = Eigen::Vector3d(0.001, 0, -0.03);
  EXPECT_TRUE(completed_prior(odometry, last, 0.05, 0.1).T_new_current.isApprox(odometry.T_new_current));
}

TEST(MotionPrior, UpIsGravityWithTheWheelsAccelerationTakenOut) {
  // A robot pitched 0.1 rad down, speeding up at 1 m/s^2 along x: its
  // accelerometer reads R^T (a - g), tilted 0.1 rad (a / g) off the up
  // direction; odometry's positions give a back.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d a(1, 0, 0), g(0, 0, -kGravity);
  std::vector<PoseSample> odometry;
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 400; ++k) {  // 2 s at 200 Hz
    const double t = k * 0.005;
    PoseSample p;
    p.t = static_cast<Timestamp>(k) * 5'000'000;
    p.T.linear() = R;
    p.T.translation() = 0.5 * a * t * t;
    odometry.push_back(p);
    ImuSample s;
    s.t = p.t;
    s.accel = R.transpose() * (a - g);
    imu.push_back(s);
  }
  const Eigen::Vector3d true_up = R.transpose() * Eigen::Vector3d::UnitZ();
  const auto up = gravity_up(imu, Eigen::Matrix3d::Identity(), odometry, 1'000'000'000, 50'000'000);
  ASSERT_TRUE(up);
  EXPECT_LT(std::acos(std::min(1.0, up->dot(true_up))), 1e-6);
  EXPECT_GT(std::acos(imu[200].accel.normalized().dot(true_up)), 0.09);  // the accelerometer alone
  // Where odometry or the IMU does not cover the frames around it: none.
  EXPECT_FALSE(gravity_up(imu, Eigen::Matrix3d::Identity(), odometry, 20'000'000, 50'000'000));
  EXPECT_FALSE(gravity_up(imu, Eigen::Matrix3d::Identity(), {}, 1'000'000'000, 50'000'000));
  // A specific force in g rather than m/s^2 is not gravity.
  for (ImuSample& s : imu) s.accel /= kGravity;
  EXPECT_FALSE(gravity_up(imu, Eigen::Matrix3d::Identity(), odometry, 1'000'000'000, 50'000'000));
}

TEST(MotionPrior, OdometryAndImuGiveTheUpDirectionOfEachFrame) {
  // A generated run (bumps, speed changes, the accelerometer's bias and
  // noise): the prior's up direction against the truth's, in the camera frame.
  const Sequence s = Sequence::open(test::generated("branch", 41, 320, 240, 3));
  const MotionPriorSource src = test::priors_of(s);
  std::vector<PoseSample> gt;
  for (const auto& g : s.ground_truth()) gt.push_back({g.t, g.T_world_body});
  std::vector<double> errors;
  for (std::size_t i = 1; i + 1 < s.frame_count(); ++i) {
    const MotionPrior p = src.between(s.timestamp(i), s.timestamp(i + 1));
    ASSERT_TRUE(p.up_current) << "frame " << i;
    const Eigen::Matrix3d R_w_c = interpolate_pose(gt, s.timestamp(i))->linear() * s.geometry().T_B_C.linear();
    errors.push_back(std::acos(std::min(1.0, p.up_current->dot(R_w_c.transpose() * Eigen::Vector3d::UnitZ()))));
  }
  // The first frame has no odometry before it to take its acceleration from.
  EXPECT_FALSE(src.between(s.timestamp(0), s.timestamp(1)).up_current);
  std::sort(errors.begin(), errors.end());
  // The accelerometer's bias (0.05 m/s^2 spread: 5 mrad) and what odometry's
  // acceleration misses: 8.5 mrad in the median here, 16.5 at most.
  EXPECT_LT(errors[errors.size() / 2], 0.015);
  EXPECT_LT(errors.back(), 0.025);
}
