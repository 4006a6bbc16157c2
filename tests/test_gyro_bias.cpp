// The gyro bias estimate, with a stand-in for the tracker: the edges alone
// would find the true rotation within edge_sigma, and the tracked rotation is
// their information-weighted blend with the prior, as Levenberg-Marquardt's is.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "host/gyro_bias.hpp"

using namespace thinobs;

namespace {

constexpr double kDt = 0.05;  // 20 Hz

double angle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

// The frame k's true rotation: a slow turn about every axis.
Eigen::Matrix3d true_rotation(int k) { return exp_rotation(Eigen::Vector3d(0.004, 0.01 * std::sin(0.2 * k), 0.002)); }

// The gyro's rotation: the true one plus its bias over the frame.
MotionPrior gyro_prior(const Eigen::Matrix3d& truth, const Eigen::Vector3d& bias) {
  MotionPrior p;
  p.source = MotionPrior::Source::odometry;
  p.gyro = true;
  p.T_new_current.linear() = exp_rotation(bias * kDt) * truth;
  return p;
}

// edge_error: where the edges alone put the rotation, off the truth.
TrackResult tracked_from(const MotionPrior& used, double prior_sigma, const Eigen::Matrix3d& truth, double edge_sigma,
                         const Eigen::Vector3d& edge_error = Eigen::Vector3d::Zero()) {
  const double prior_info = 1 / (prior_sigma * prior_sigma), edge_info = 1 / (edge_sigma * edge_sigma);
  const Eigen::AngleAxisd off(exp_rotation(edge_error) * truth * used.T_new_current.linear().transpose());
  TrackResult r;
  r.T_new_current.linear() =
      exp_rotation(off.angle() * off.axis() * edge_info / (edge_info + prior_info)) * used.T_new_current.linear();
  r.covariance = Eigen::Matrix<double, 6, 6>::Identity() / (edge_info + prior_info);
  return r;
}

// Runs `frames` frames; the error of the last tracked rotation [rad].
double run(GyroBias& g, const Eigen::Vector3d& bias, int frames, double edge_sigma) {
  double error = 0;
  for (int k = 0; k < frames; ++k) {
    const MotionPrior raw = gyro_prior(true_rotation(k), bias);
    const TrackResult t = tracked_from(g.corrected(raw, kDt), g.rotation_sigma(kDt), true_rotation(k), edge_sigma);
    error = angle(t.T_new_current.linear() * true_rotation(k).transpose());
    g.update(raw, kDt, t);
  }
  return error;
}

}  // namespace

TEST(GyroBias, LearnsAConstantBiasAndTakesItOut) {
  const Eigen::Vector3d bias(0.002, -0.003, 0.001);  // rad/s, in the camera frame
  GyroBias g{TrackerParams{}};
  run(g, bias, 60, 3e-4);
  EXPECT_LT((g.rate_error() + bias).norm(), 0.15 * bias.norm()) << g.rate_error().transpose();
  const MotionPrior raw = gyro_prior(true_rotation(60), bias);
  EXPECT_LT(angle(g.corrected(raw, kDt).T_new_current.linear() * true_rotation(60).transpose()),
            0.2 * angle(raw.T_new_current.linear() * true_rotation(60).transpose()));
}

TEST(GyroBias, ABiasLargerThanExpectedIsTakenOutAtOnce) {
  // EuRoC's V1_01: 0.08 rad/s about one axis, 4 mrad a frame, where a
  // calibrated gyro's few mrad/s are expected.
  const Eigen::Vector3d bias(0, 0, 0.08);
  TrackerParams p;
  GyroBias g{p};
  EXPECT_NEAR(g.rotation_sigma(kDt), p.gyro_rotation_sigma, 1e-12);
  run(g, bias, 1, 3e-4);
  // After the first frame the next prior is off by less than its own sigma:
  // the bias is mostly out, and what is left is in the prior's weight.
  const MotionPrior next = g.corrected(gyro_prior(true_rotation(1), bias), kDt);
  EXPECT_LT(angle(next.T_new_current.linear() * true_rotation(1).transpose()), next.rotation_sigma);
  EXPECT_LT(angle(next.T_new_current.linear() * true_rotation(1).transpose()), 1e-3);
  // Held at its expected weight, uncorrected, the prior would keep the pose
  // mrad off; learnt, the bias is gone and the prior tightens again.
  const TrackResult held =
      tracked_from(gyro_prior(true_rotation(39), bias), p.gyro_rotation_sigma, true_rotation(39), 3e-4);
  EXPECT_GT(angle(held.T_new_current.linear() * true_rotation(39).transpose()), 1e-3);
  GyroBias learning{p};
  EXPECT_LT(run(learning, bias, 40, 3e-4), 3e-4);
  EXPECT_LT(learning.rotation_sigma(kDt), 1e-3);
}

TEST(GyroBias, EdgesThatErrAsTheySayDoNotLoosenThePrior) {
  // A wall ahead: the edges cannot tell pitch from vertical translation, and
  // their rotation errs by 2 mrad a frame, as their covariance says. That is
  // their error, not the gyro's: the prior stays at its noise, the bias near 0.
  // (Counting the edges' error as the prior's loosened it to about 2 mrad.)
  const double edge_sigma = 2e-3;
  TrackerParams p;
  GyroBias g{p};
  unsigned state = 12345;
  const auto uniform = [&] {  // deterministic, in (-1, 1)
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1 << 23) - 1;
  };
  for (int k = 0; k < 200; ++k) {
    const MotionPrior raw = gyro_prior(true_rotation(k), Eigen::Vector3d::Zero());
    // Uniform in (-a, a) has sigma a / sqrt(3).
    const Eigen::Vector3d error = std::sqrt(3.0) * edge_sigma * Eigen::Vector3d(uniform(), uniform(), uniform());
    g.update(raw, kDt, tracked_from(g.corrected(raw, kDt), g.rotation_sigma(kDt), true_rotation(k), edge_sigma, error));
  }
  EXPECT_LT(g.rotation_sigma(kDt), 1.5 * p.gyro_rotation_sigma);
  EXPECT_LT(g.rate_error().norm() * kDt, p.gyro_rotation_sigma);
}

TEST(GyroBias, AFrameAfterASkippedOneHasTwiceTheError) {
  // A bias turns more in more time: a broken frame skipped, the next prior
  // spans two frames' time and errs twice as much.
  GyroBias g{TrackerParams{}};
  run(g, Eigen::Vector3d(0, 0, 0.08), 1, 3e-4);
  ASSERT_GT(g.rotation_sigma(kDt), TrackerParams{}.gyro_rotation_sigma);
  EXPECT_NEAR(g.rotation_sigma(2 * kDt), 2 * g.rotation_sigma(kDt), 1e-12);
}

TEST(GyroBias, AgreeingFramesKeepThePriorAtItsNoise) {
  TrackerParams p;
  GyroBias g{p};
  run(g, Eigen::Vector3d::Zero(), 30, 3e-4);
  EXPECT_NEAR(g.rotation_sigma(kDt), p.gyro_rotation_sigma, 1e-12);
  EXPECT_LT(g.rate_error().norm(), 1e-9);
}

TEST(GyroBias, LeavesOtherPriorsAlone) {
  GyroBias g{TrackerParams{}};
  run(g, Eigen::Vector3d(0.01, 0, 0), 20, 3e-4);
  MotionPrior odometry;
  odometry.source = MotionPrior::Source::odometry;
  odometry.T_new_current.linear() = true_rotation(3);
  EXPECT_TRUE(g.corrected(odometry, kDt).T_new_current.isApprox(odometry.T_new_current));
  const Eigen::Vector3d before = g.rate_error();
  TrackResult lost;
  lost.lost = true;
  g.update(gyro_prior(true_rotation(3), Eigen::Vector3d(1, 1, 1)), kDt, lost);
  EXPECT_EQ(g.rate_error(), before);
}
