// The gyro bias estimate, with a stand-in for the tracker: the edges alone
// would find the true rotation within edge_sigma, and the tracked rotation is
// their information-weighted blend with the prior, as Levenberg-Marquardt's is.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "host/estimation/gyro_bias.hpp"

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
    g.update(raw, kDt, &t);
  }
  return error;
}

// A run with the priors' up direction (GyroBias's gravity), camera frame.
struct GravityRun {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();        // the gyro's, rad/s
  Eigen::Vector3d edge_pull = Eigen::Vector3d::Zero();   // where the edges put the rotation, rad/s off the truth
  Eigen::Vector3d accel_tilt = Eigen::Vector3d::Zero();  // the accelerometer's up off the true one, rad
  double turn_rate = 0;                                  // rad/s about the up direction
  bool gravity = true, tracked = true;
};

const Eigen::Vector3d kUp = Eigen::Vector3d(0.05, -1, 0.02).normalized();  // camera y is down

// Runs `frames` frames of r: a turn about the up direction, and a shake of
// 2 mrad a frame about the other axes (bumps); the edges and the
// accelerometer err by about 1 mrad a frame.
void run_with_gravity(GyroBias& g, const GravityRun& r, int frames) {
  unsigned state = 777;
  const auto noise = [&](double sigma) {  // deterministic, uniform with this sigma
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      state = state * 1664525u + 1013904223u;
      v[i] = std::sqrt(3.0) * sigma * ((state >> 8) / double(1 << 23) - 1);
    }
    return v;
  };
  Eigen::Vector3d up = kUp;  // the true one
  for (int k = 0; k < frames; ++k) {
    const Eigen::Matrix3d truth =
        exp_rotation(r.turn_rate * kDt * up + 0.002 * Eigen::Vector3d(std::sin(0.9 * k), 0, std::cos(0.7 * k)));
    MotionPrior raw = gyro_prior(truth, r.bias);
    if (r.gravity) raw.up_current = exp_rotation(r.accel_tilt + noise(1e-3)) * up;
    const MotionPrior used = g.corrected(raw, kDt);
    const TrackResult t = tracked_from(used, used.rotation_sigma, truth, 9e-4, r.edge_pull * kDt + noise(9e-4));
    g.update(raw, kDt, r.tracked ? &t : nullptr);
    up = truth * up;
  }
}

// The rate error's part about the axes gravity sees, and about the up direction.
Eigen::Vector3d tilt_part(const Eigen::Vector3d& v) { return v - kUp * kUp.dot(v); }

}  // namespace

TEST(GyroBias, GravityTellsTheEdgesPullFromABias) {
  // white_wall: the floor's edges alone pull the pitch by 0.015 rad/s frame
  // after frame, and the gyro has no bias. Without gravity the pull is learnt
  // as one; with it, the carried up direction stays on the accelerometer's,
  // and the pull is the edges'.
  GravityRun r;
  r.edge_pull = Eigen::Vector3d(-0.015, 0, 0);
  r.turn_rate = 0.1;
  GyroBias with{TrackerParams{}};
  run_with_gravity(with, r, 90);
  r.gravity = false;
  GyroBias without{TrackerParams{}};
  run_with_gravity(without, r, 90);
  EXPECT_LT(without.rate_error().x(), -0.008) << without.rate_error().transpose();
  EXPECT_LT(std::abs(with.rate_error().x()), 0.003) << with.rate_error().transpose();
  EXPECT_LT(with.edge_pull().x(), -0.008) << with.edge_pull().transpose();
}

TEST(GyroBias, GravityConfirmsABiasTheEdgesShow) {
  // A pitch and roll bias the edges see too. In the first frames the edges'
  // pull takes a part of it (half a second in: 8.7 mrad/s left against 5.5
  // without gravity); after two seconds gravity has told them apart, and less
  // is left than the edges alone leave.
  GravityRun r;
  r.bias = Eigen::Vector3d(0.01, 0, -0.008);
  r.turn_rate = 0.1;
  GyroBias g{TrackerParams{}};
  run_with_gravity(g, r, 40);
  GravityRun no_gravity = r;
  no_gravity.gravity = false;
  GyroBias edges_alone{TrackerParams{}};
  run_with_gravity(edges_alone, no_gravity, 40);
  EXPECT_LT((g.rate_error() + r.bias).norm(), 0.003) << g.rate_error().transpose();
  EXPECT_LT((g.rate_error() + r.bias).norm(), 0.6 * (edges_alone.rate_error() + r.bias).norm());
}

TEST(GyroBias, GravityAloneLearnsThePitchAndRollBias) {
  // No frame tracked (mono without a map): gravity still learns the two axes
  // it sees, over seconds, and leaves the turn about up alone.
  GravityRun r;
  r.bias = Eigen::Vector3d(0.01, 0.004, -0.01);
  r.tracked = false;
  GyroBias g{TrackerParams{}};
  run_with_gravity(g, r, 200);
  EXPECT_LT(tilt_part(g.rate_error() + r.bias).norm(), 0.002) << g.rate_error().transpose();
  EXPECT_LT(std::abs(kUp.dot(g.rate_error())), 0.001) << g.rate_error().transpose();
}

TEST(GyroBias, AnAccelerometersOwnTiltIsNotTakenForABias) {
  // The accelerometer's up is 15 mrad off the true one (its bias), fixed in
  // the camera, while the robot turns about up: the gyro-carried up, started
  // on the accelerometer's, turns its offset around. Learnt as the
  // accelerometer's tilt, it is not taken for a bias; with no tilt expected of
  // the accelerometer, it is.
  GravityRun r;
  r.accel_tilt = Eigen::Vector3d(0.015, 0, 0);
  r.turn_rate = 0.5;
  GyroBias g{TrackerParams{}};
  run_with_gravity(g, r, 200);
  TrackerParams untilted;
  untilted.accel_tilt_sigma = 0;
  GyroBias h{untilted};
  run_with_gravity(h, r, 200);
  EXPECT_LT(tilt_part(g.rate_error()).norm(), 0.0015) << g.rate_error().transpose();
  EXPECT_GT(tilt_part(h.rate_error()).norm(), 0.004) << h.rate_error().transpose();
}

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
    const TrackResult t =
        tracked_from(g.corrected(raw, kDt), g.rotation_sigma(kDt), true_rotation(k), edge_sigma, error);
    g.update(raw, kDt, &t);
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
  g.update(gyro_prior(true_rotation(3), Eigen::Vector3d(1, 1, 1)), kDt, &lost);
  EXPECT_EQ(g.rate_error(), before);
}
