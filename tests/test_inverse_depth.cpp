#include <gtest/gtest.h>

#include "fixtures.hpp"

#include "host/estimation/inverse_depth.hpp"

using namespace thinobs;

namespace {
RectifiedGeometry geometry() { return test::vga_geometry(); }
}  // namespace

TEST(InverseDepth, ForwardMotionBringsAPointCloserByHand) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, -0.1);  // the camera moves 10 cm forward
  const Propagated p = propagate({319.5, 239.5}, {0.5, 0.01}, T, geometry(), 0.0);
  ASSERT_TRUE(p.valid);
  EXPECT_NEAR(p.estimate.rho, 1 / 1.9, 1e-12);  // 2 m -> 1.9 m
  // d rho' / d rho = 1 / (1 + rho v_z)^2 = 1 / 0.95^2.
  EXPECT_NEAR(p.estimate.variance, 0.01 / std::pow(0.95, 4), 1e-12);
  EXPECT_NEAR(p.pixel.x(), 319.5, 1e-9);
  // Off-axis, the point moves outwards in the image.
  const Propagated q = propagate({419.5, 239.5}, {0.5, 0.01}, T, geometry(), 0.001);
  EXPECT_NEAR(q.pixel.x(), 319.5 + 100 * 2 / 1.9, 1e-9);
  EXPECT_NEAR(q.estimate.variance, 0.01 / std::pow(0.95, 4) + 1e-6, 1e-12);
}

TEST(InverseDepth, RotationKeepsDepthOnTheAxisAndBehindIsInvalid) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Propagated p = propagate({319.5, 239.5}, {0.25, 0.0}, T, geometry(), 0.0);
  ASSERT_TRUE(p.valid);
  EXPECT_NEAR(p.estimate.rho, 0.25 / std::cos(0.1), 1e-12);  // z' = 4 cos(0.1)
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_FALSE(propagate({319.5, 239.5}, {0.25, 0.0}, T, geometry(), 0.0).valid);
}

TEST(InverseDepth, FusionIsTheScalarKalmanUpdate) {
  const InverseDepth post = fuse({0.5, 0.04}, 0.6, 0.01);
  // K = 0.04 / 0.05 = 0.8; rho = 0.5 + 0.8 * 0.1; P = 0.2 * 0.04.
  EXPECT_NEAR(post.rho, 0.58, 1e-12);
  EXPECT_NEAR(post.variance, 0.008, 1e-12);
  // A vague measurement barely moves it; a sure one takes over.
  EXPECT_NEAR(fuse({0.5, 0.01}, 2.0, 1e6).rho, 0.5, 1e-6);
  EXPECT_NEAR(fuse({0.5, 100}, 2.0, 1e-6).rho, 2.0, 1e-6);
  EXPECT_EQ(fuse({0.5, 0.01}, 1e6, 1e-9).rho, kMaxInverseDepth);
}

TEST(InverseDepth, DisparityConversionsFollowUEqualsBfd) {
  const RectifiedGeometry g = geometry();
  EXPECT_NEAR(disparity_of(0.5, g), 30.0, 1e-12);  // 0.12 * 500 * 0.5
  EXPECT_NEAR(inverse_depth_of(30.0, g), 0.5, 1e-12);
  RectifiedGeometry mono = g;
  mono.baseline = 0;  // one camera: the disparity of a 1 m baseline
  EXPECT_NEAR(disparity_of(0.5, mono), 250.0, 1e-12);
  EXPECT_NEAR(mono.disparity_to_depth(250.0), 2.0, 1e-12);
}

TEST(InverseDepth, LandingVarianceIsTheFirstOrderSpreadOfTheProjection) {
  // Against finite differences of the projection of a + rho b along the normal.
  const RectifiedGeometry g = test::vga_geometry();
  const Eigen::Vector3d a(-0.2, 0.3, 1.0), b(0.01, -0.004, -0.03);
  const double rho = 1.6;
  const Eigen::Vector2d normal = Eigen::Vector2d(0.3, 0.9).normalized();
  const auto across = [&](const Eigen::Vector3d& bb) {
    const Eigen::Vector3d X = a + rho * bb;
    return normal.dot(Eigen::Vector2d(g.fx * X.x() / X.z() + g.cx, g.fy * X.y() / X.z() + g.cy));
  };
  Eigen::RowVector3d J;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d h = 1e-7 * Eigen::Vector3d::Unit(k);
    J(k) = (across(b + h) - across(b - h)) / 2e-7;
  }
  Eigen::Matrix3d cov;
  cov << 4e-6, 1e-6, -2e-6, 1e-6, 9e-6, 0.5e-6, -2e-6, 0.5e-6, 2.5e-5;
  const double expected = J * cov * J.transpose();
  EXPECT_NEAR(landing_variance_px2(a + rho * b, rho, normal, cov, g), expected, 1e-6 * expected);
  // A point at infinity does not move with the translation.
  EXPECT_EQ(landing_variance_px2(a, 0.0, normal, cov, g), 0.0);
}
