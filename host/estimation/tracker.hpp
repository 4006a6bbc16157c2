#pragma once
// Frame-to-frame tracking (paper Eq. 1 and 2): Levenberg-Marquardt on the
// distance, along the matched new edge's gradient, between each current edge
// warped by its inverse depth and the nearest edge of the new frame, plus
// priors that hold the motion near the odometry/IMU prior.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "host/estimation/inverse_depth.hpp"
#include "host/estimation/motion_prior.hpp"
#include "host/loop_threads.hpp"
#include "stages/stages.hpp"

namespace thinobs {

// An edge of the current frame with what mapping knows of its depth.
struct TrackedEdge {
  Eigen::Vector2d pixel;
  Eigen::Vector2d gradient;
  InverseDepth depth;
};

struct TrackerParams {
  // px: a warped edge matches the nearest new edge within this distance;
  // edges that land within it of the image's border under the prior are
  // not counted (their search is cut by the border).
  double search_radius_px = 10;
  // Robust weight: quadratic within, linear beyond. About twice a match's
  // noise (matched residuals' rms 0.8-1.1 px, temporal_sigma_px 0.5): edges
  // whose map depth is off pull the step less (at 2 px, tracking on the
  // map's depths shortened a forward step, on the true ones not).
  double huber_px = 1;
  double max_angle_deg = 45;       // gradient directions of a match agree within this
  // Noise of Eq. 2's priors per frame: what odometry or a gyro measured, and
  // what constant velocity only guesses (lambda = 1 / sigma^2).
  // rad: a measured rotation whose prior has no rotation_sigma of its own
  // (odometry's without a gyro: its yaw, pitch and roll unseen)
  double prior_rotation_sigma = 0.002;
  // rad: the noise of a gyro's rotation over one frame, its bias taken out:
  // a MEMS gyro's noise (EuRoC's ADIS16448: 1.7e-4 rad/s/sqrt(Hz), 4e-5 rad
  // over 50 ms) and what the bias estimate cannot follow.
  double gyro_rotation_sigma = 0.00025;
  // 1: learn the gyro's bias from the tracked frames and take it out of the
  // priors (GyroBias); 0: the gyro's rotation as it is. A gyro's bias
  // (0.003 rad/s, 1.5e-4 rad a frame at 20 Hz) is the prior's largest error.
  int learn_gyro_bias = 1;
  // rad/s: the bias expected of the gyro before any frame is tracked (one
  // calibrated at rest: a few mrad/s). A larger one (EuRoC V1_01's raw gyro:
  // 0.08 rad/s) is taken as what the first frame that shows it says (GyroBias).
  double gyro_bias_sigma = 0.005;
  // rad/s per sqrt(s): how fast the bias wanders (temperature): MEMS gyros'
  // bias instability is 1e-4 to 1e-3 rad/s over minutes. It keeps the
  // estimate following rather than frozen.
  double gyro_bias_walk = 0.0005;
  // Gravity as the reference for pitch and roll (GyroBias), where the priors
  // bring an up direction (imu0's accelerometer with odom0's acceleration
  // taken out). rad: its noise a frame: the accelerometer's noise, vibration
  // and what the wheels' acceleration misses (1-5 mrad on the standard set);
  // 0: gravity not used.
  double gravity_tilt_sigma = 0.005;
  // rad: the accelerometer's own tilt off gravity (its bias over g: 0.1 m/s^2
  // is 10 mrad), learnt as the robot turns.
  double accel_tilt_sigma = 0.02;
  // rad/s: how far the edges may pull the rotation the same way frame after
  // frame (a view of the floor alone pulls the pitch by 0.015 rad/s on
  // white_wall), and s: for how long such a pull lasts.
  double edge_pull_sigma = 0.01;
  double edge_pull_time = 2;
  // Noise of odometry's translation over a frame. Wheels measure the step's
  // length worst (their radius, slip: a scale error of a few % that lasts the
  // run), so along the step it is left loose for the edges to measure
  // (held tight, the wheels' scale error became stereo's drift). Across
  // the step it stays at 2 mm: loosened, the
  // vertical trades with the pitch and a gyro's bias is learnt worse
  // (Detector.LearnsTheGyroBiasAndTracksTheTrueRotation).
  double prior_translation_sigma = 0.002;  // m: across the step
  double prior_along_track_sigma = 0.01;   // m: along odometry's own step
  // 1: take the depths' noise out of the edge term's translation. Matched
  // against noisy inverse depths, plain least squares shortens the
  // translation by about var(rho) / rho^2 (regression dilution: 4 % at a
  // 20 % depth error); the corrected score subtracts each edge's expected
  // share of it. 0: plain least squares.
  int depth_noise_correction = 1;
  double guess_rotation_sigma = 0.02;     // rad: a constant-velocity rotation
  double guess_translation_sigma = 0.02;  // m: a constant-velocity translation
  // Neighbouring edges' errors are not independent (one blur, one texture):
  // the edge term counts as at most this many independent matches (0: no limit).
  int effective_edges = 100;
  int max_iterations = 12;
  int max_edges = 1500;            // track with at most this many edges, spread over the image (0: all)
  int min_matches = 30;            // fewer: tracking is lost
  double min_match_share = 0.2;    // or fewer than this share of the edges
  // A tracked step farther from the odometry's than this share of its length
  // (plus 3 prior_translation_sigma) is flagged unreliable
  // (FrameResult::tracking_unreliable): slipping wheels, a camera that sees
  // only moving things. The tracker's compromise stays the motion.
  double prior_disagreement = 0.25;
};

struct TrackResult {
  Eigen::Isometry3d T_new_current = Eigen::Isometry3d::Identity();  // p_new = T p_current
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();  // of (w, v)
  int matches = 0;
  double rms_px = 0;  // of the matched residuals
  int iterations = 0;
  bool lost = false;  // too few matches: the caller resets rather than trusting the pose
};

// threads: where the edges' sums run (the results do not depend on it).
TrackResult track(const std::vector<TrackedEdge>& edges, const EdgeMap& new_edges, const DistanceField& field,
                  const RectifiedGeometry& g, const MotionPrior& prior, const TrackerParams& params,
                  LoopThreads threads = LoopThreads::openmp);

}  // namespace thinobs
