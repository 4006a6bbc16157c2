// LM tracking recovers a known motion from synthetic edges.
#include <gtest/gtest.h>

#include "fixtures.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif
#include <algorithm>
#include <functional>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <random>

#include "host/estimation/motion_prior.hpp"
#include "host/estimation/tracker.hpp"
#include "host/io/sequence.hpp"
#include "host/pipeline/backends.hpp"
#include "tools/io/pfm.hpp"

using namespace thinobs;

namespace {

RectifiedGeometry geometry() { return test::vga_geometry(); }

struct Synthetic {
  std::vector<TrackedEdge> current;
  EdgeMap next;
  DistanceField field;
};

// Edge points at 1.5-4 m with random gradient directions, seen now (on the
// pixel grid) and after the motion T (the new edge map, on its grid too).
Synthetic make_scene(const Eigen::Isometry3d& T, int count, std::uint32_t seed) {
  const RectifiedGeometry g = geometry();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(20, 619), uy(20, 459);
  std::uniform_real_distribution<double> depth(1.5, 4.0), angle(0, 2 * M_PI);
  Synthetic s;
  s.next.mask = cv::Mat1b(480, 640, uchar(0));
  s.next.index = cv::Mat1i(480, 640, -1);
  for (int i = 0; i < count; ++i) {
    const int x = ux(rng), y = uy(rng);
    const double z = depth(rng), a = angle(rng);
    const Eigen::Vector3d X = g.back_project(x, y, z);
    const Eigen::Vector3d Xn = T * X;
    const double u = g.fx * Xn.x() / Xn.z() + g.cx, v = g.fy * Xn.y() / Xn.z() + g.cy;
    const int nx = static_cast<int>(std::lround(u)), ny = static_cast<int>(std::lround(v));
    if (nx < 0 || ny < 0 || nx >= 640 || ny >= 480 || s.next.mask(ny, nx)) continue;
    const Eigen::Vector2d grad(30 * std::cos(a), 30 * std::sin(a));
    s.current.push_back({Eigen::Vector2d(x, y), grad, {1.0 / z, 1e-6}});
    s.next.mask(ny, nx) = 255;
    s.next.index(ny, nx) = static_cast<int>(s.next.edges.size());
    EdgePixel e = edge_pixel(nx, ny, static_cast<float>(grad.x()), static_cast<float>(grad.y()));
    e.sx = static_cast<float>(u), e.sy = static_cast<float>(v);  // where the edge really is
    s.next.edges.push_back(e);
  }
  make_backend("ref")->distance(s.next, DistanceParams{}, s.field);
  return s;
}

Eigen::Isometry3d motion(double forward, double lateral, double yaw_deg, double pitch_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(pitch_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(lateral, 0, -forward);
  return T;
}

// Tracks s from a prior of the given motion; prior_sigma 0 keeps the defaults.
TrackResult track_from(const Synthetic& s, const Eigen::Isometry3d& prior_motion, double prior_sigma = 0) {
  MotionPrior prior;
  prior.source = MotionPrior::Source::odometry;
  prior.T_new_current = prior_motion;
  TrackerParams p;
  if (prior_sigma > 0) p.prior_rotation_sigma = p.prior_translation_sigma = p.prior_along_track_sigma = prior_sigma;
  return track(s.current, s.next, s.field, geometry(), prior, p);
}

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
}

}  // namespace

TEST(Tracker, RecoversAKnownMotionFromAnOffPrior) {
  const Eigen::Isometry3d truth = motion(0.03, 0.008, 0.6, -0.3);
  const Synthetic s = make_scene(truth, 900, 1);
  // A wheel-odometry-like prior, a little off, and weak: the edges decide.
  const TrackResult r = track_from(s, motion(0.027, 0.0, 0.4, 0.0), 0.05);
  EXPECT_FALSE(r.lost);
  EXPECT_GT(r.matches, 0.9 * s.current.size());
  EXPECT_LT(rotation_error_deg(r.T_new_current, truth), 0.03);
  EXPECT_LT((r.T_new_current.translation() - truth.translation()).norm(), 0.002);
  EXPECT_LT(r.rms_px, 0.5) << "what remains is the pixel grid's rounding";
  // The covariance is a covariance.
  EXPECT_GT(r.covariance.diagonal().minCoeff(), 0);
}

#ifdef _OPENMP
TEST(Tracker, ThePoseDoesNotDependOnTheCores) {
  const Eigen::Isometry3d truth = motion(0.03, 0.008, 0.6, -0.3);
  const Synthetic s = make_scene(truth, 900, 1);
  MotionPrior prior;
  prior.source = MotionPrior::Source::odometry;
  prior.T_new_current = motion(0.027, 0.0, 0.4, 0.0);
  const TrackResult serial = track(s.current, s.next, s.field, geometry(), prior, {}, LoopThreads::caller);
  const int cores = omp_get_max_threads();
  for (int threads : {1, 2, 3, 7}) {
    omp_set_num_threads(threads);
    for (LoopThreads where : {LoopThreads::openmp, LoopThreads::opencv}) {
      cv::setNumThreads(threads);
      const TrackResult r = track(s.current, s.next, s.field, geometry(), prior, {}, where);
      const char* pool = where == LoopThreads::openmp ? " threads of OpenMP" : " threads of OpenCV";
      EXPECT_TRUE(r.T_new_current.matrix() == serial.T_new_current.matrix()) << threads << pool;
      EXPECT_TRUE(r.covariance == serial.covariance) << threads << pool;
      EXPECT_EQ(r.matches, serial.matches) << threads << pool;
      EXPECT_EQ(r.iterations, serial.iterations) << threads << pool;
    }
  }
  cv::setNumThreads(-1);
  omp_set_num_threads(cores);
}
#endif

TEST(Tracker, StrongPriorsHoldThePoseAtThePrior) {
  const Eigen::Isometry3d truth = motion(0.03, 0.0, 0.5, 0.0);
  const Synthetic s = make_scene(truth, 900, 2);
  MotionPrior prior;
  prior.source = MotionPrior::Source::odometry;
  prior.T_new_current = motion(0.02, 0.0, 0.5, 0.0);
  TrackerParams p;
  p.prior_translation_sigma = p.prior_along_track_sigma = 1e-5;  // the rotation's prior stays at its default
  const TrackResult r = track(s.current, s.next, s.field, geometry(), prior, p);
  EXPECT_NEAR(r.T_new_current.translation().z(), -0.02, 5e-4) << "lambda_v large: v stays at v0";
  // The same numbers as a constant-velocity guess: its own, weaker noise applies.
  prior.source = MotionPrior::Source::constant_velocity;
  const TrackResult guessed = track(s.current, s.next, s.field, geometry(), prior, p);
  EXPECT_NEAR(guessed.T_new_current.translation().z(), -0.03, 2e-3) << "a guess gives way to the edges";
  // Edge information capped at one independent match: a measured prior of 2 mm wins.
  prior.source = MotionPrior::Source::odometry;
  p.prior_translation_sigma = p.prior_along_track_sigma = 0.002;
  p.effective_edges = 1;
  EXPECT_NEAR(track(s.current, s.next, s.field, geometry(), prior, p).T_new_current.translation().z(), -0.02, 2e-3);
  p.effective_edges = 0;
  EXPECT_NEAR(track(s.current, s.next, s.field, geometry(), prior, p).T_new_current.translation().z(), -0.03, 2e-3)
      << "900 independent edges outweigh it";
}

TEST(Tracker, OdometryGivesWayAlongItsStepNotSideways) {
  // The wheels' step 10 % short and 3 mm to the side of the truth; the rotation right (a gyro's).
  const Eigen::Isometry3d truth = motion(0.03, 0.003, 0.3, 0.0);
  const Synthetic s = make_scene(truth, 900, 5);
  const Eigen::Isometry3d wheels = motion(0.027, 0.0, 0.3, 0.0);
  const Eigen::Vector3d t = track_from(s, wheels).T_new_current.translation();  // the default priors
  const double forward_kept = (t.z() - truth.translation().z()) / (wheels.translation().z() - truth.translation().z());
  const double sideways_kept = (t.x() - truth.translation().x()) / (wheels.translation().x() - truth.translation().x());
  // Measured: 0.03 and 0.51 of the prior's error kept (0.02 and 0.04 with the prior as loose across).
  EXPECT_LT(std::abs(forward_kept), 0.1) << "along the step the edges decide";
  EXPECT_GT(sideways_kept, 0.3) << "sideways the odometry holds";
}

TEST(Tracker, NoisyDepthsDoNotShortenTheStep) {
  const Eigen::Isometry3d truth = motion(0.03, 0.0, 0.0, 0.0);
  Synthetic s = make_scene(truth, 1500, 6);
  // Each depth 25 % off at random, and its variance says so.
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  for (TrackedEdge& e : s.current) {
    const double sigma = 0.25 * e.depth.rho;
    e.depth = {e.depth.rho + sigma * n01(rng), sigma * sigma};
  }
  s.current.erase(
      std::remove_if(s.current.begin(), s.current.end(), [](const TrackedEdge& e) { return !(e.depth.rho > 0.05); }),
      s.current.end());
  MotionPrior prior;
  prior.source = MotionPrior::Source::constant_velocity;  // weak: the edges decide
  prior.T_new_current = motion(0.025, 0.0, 0.0, 0.0);
  TrackerParams p;
  p.effective_edges = 0;
  const auto forward = [&](int correction) {
    p.depth_noise_correction = correction;
    return -track(s.current, s.next, s.field, geometry(), prior, p).T_new_current.translation().z() / 0.03;
  };
  const double plain = forward(0), corrected = forward(1);
  std::cout << "forward step over the truth: plain " << plain << ", corrected " << corrected << "\n";
  // Measured: 0.932 and 0.984. What is left is of second order (the noise's
  // own weight, 1 / rho's curvature).
  EXPECT_LT(plain, 0.96) << "regression dilution: var(rho) / rho^2 is 6 %";
  EXPECT_LT(1 - corrected, (1 - plain) / 3) << "the correction takes out most of it";
  EXPECT_GT(corrected, 0.975);
}

TEST(Tracker, TooFewMatchesIsLost) {
  const Eigen::Isometry3d truth = motion(0.03, 0.0, 0.0, 0.0);
  Synthetic s = make_scene(truth, 900, 3);
  // The new frame shows something else: the edges moved 12-33 px sideways, beyond the 10 px search radius.
  const Synthetic other = make_scene(motion(0.03, 0.1, 0.0, 0.0), 900, 3);
  MotionPrior prior;
  prior.T_new_current = truth;
  const TrackResult r = track(s.current, other.next, other.field, geometry(), prior, {});
  EXPECT_TRUE(r.lost);
  EXPECT_TRUE(track({}, s.next, s.field, geometry(), prior, {}).lost) << "no edges at all";
}

TEST(Tracker, DenseEdgeMapsDoNotPullTheMotionShort) {
  // 12,000 edges, as many as a 640x480 frame gives: nearest-edge matching stays unbiased.
  const Eigen::Isometry3d truth = motion(0.024, 0.0, 0.1, 0.0);
  const Synthetic s = make_scene(truth, 12000, 1);
  const TrackResult r = track_from(s, motion(0.0244, 0.0, 0.0, 0.0), 0.05);
  EXPECT_FALSE(r.lost);
  EXPECT_LT((r.T_new_current.translation() - truth.translation()).norm(), 0.002);
}

// Tracks every frame pair of a rendered sequence on its real edges, each
// given its ground-truth depth, from `prior_of` the pair; the mean tracked
// translation along the true one, over the true one's length.
double along_track_on_true_depths(const Sequence& seq, const EdgeParams& edge_params, const TrackerParams& params,
                                  const std::function<MotionPrior(Timestamp, Timestamp)>& prior_of) {
  const RectifiedGeometry& g = seq.geometry();
  const auto backend = make_backend("ref");
  const EdgePlan plan = edge_plan(edge_params);
  std::vector<PoseSample> truth;
  for (const auto& s : seq.ground_truth()) truth.push_back({s.t, s.T_world_body});
  double along = 0;
  int steps = 0;
  for (std::size_t i = 0; i + 1 < seq.frame_count(); ++i) {
    const auto f0 = seq.load(i), f1 = seq.load(i + 1);
    EXPECT_TRUE(f0 && f1);
    if (!f0 || !f1) return 0;
    EdgeMap e0, e1;
    DistanceField field;
    backend->edges(f0->left, plan, e0);
    backend->edges(f1->left, plan, e1);
    backend->distance(e1, DistanceParams{}, field);  // the default reach, the tracker's default search radius
    const cv::Mat1f gt = pfm::read(seq.dir() / "gt" / "disparity" / (std::to_string(f0->t) + ".pfm"));
    std::vector<TrackedEdge> edges;
    // Edges near a depth step have no single true depth: the DoG puts a thin
    // object's crossings up to 3 px outside it, on the background. Left out.
    const int R = 3;
    const auto smooth_depth = [&](const EdgePixel& e) {
      if (e.x < R || e.y < R || e.x + R >= gt.cols || e.y + R >= gt.rows) return false;
      float lo = gt(e.y, e.x), hi = lo;
      for (int dy = -R; dy <= R; ++dy)
        for (int dx = -R; dx <= R; ++dx) lo = std::min(lo, gt(e.y + dy, e.x + dx)), hi = std::max(hi, gt(e.y + dy, e.x + dx));
      return lo > 0 && hi < 1.05f * lo;
    };
    for (const EdgePixel& e : e0.edges)
      if (smooth_depth(e)) edges.push_back({{double(e.sx), double(e.sy)}, {e.gx, e.gy}, {gt(e.y, e.x) / g.disparity_scale(), 1e-8}});
    const TrackResult r = track(edges, e1, field, g, prior_of(f0->t, f1->t), params);
    EXPECT_FALSE(r.lost) << "frame " << i;
    const Eigen::Isometry3d T = g.T_B_C.inverse() * interpolate_pose(truth, f1->t)->inverse() * *interpolate_pose(truth, f0->t) * g.T_B_C;
    along += r.T_new_current.translation().dot(T.translation()) / T.translation().squaredNorm();
    ++steps;
  }
  return along / steps;
}

TEST(Tracker, TrueDepthsOnRenderedFramesGiveTheForwardMotion) {
  // Real edges of rendered 640x480 frames, each given its ground-truth depth:
  // what is left is the matching's own error (0.987 here, 0.993 while the
  // edges near the border were counted; docs/RESULTS.md);
  // more than 3 % would be a bias.
  const Sequence seq = Sequence::open(test::generated("pole", 14, 640, 480));
  const MotionPriorSource priors = test::priors_of(seq);
  TrackerParams edges_decide;  // the edges alone, every one counted, weak priors
  edges_decide.effective_edges = 0;
  edges_decide.prior_rotation_sigma = edges_decide.prior_translation_sigma = 0.01;
  const double along = along_track_on_true_depths(seq, EdgeParams{}, edges_decide,
                                                  [&](Timestamp a, Timestamp b) { return priors.between(a, b); });
  std::cout << "tracked / true translation along the motion: " << along << "\n";
  EXPECT_NEAR(along, 1.0, 0.03);
}

TEST(Tracker, EdgesNearTheBorderDoNotPullTheStepShort) {
  // white_wall's floor, driven over, on its true depths and rotation: the
  // edges near the bottom of the image leave the view, or have their
  // search cut by the border, as the step grows, so their cost falls as it
  // shortens while the others' is least at the true step (RESULTS.md,
  // motion). Started from wheels 3 % short, Levenberg-Marquardt refused the
  // longer steps: 0.990 of the true one with them counted, 0.997 without.
  // Weak floor edges, as the edge threshold's controller keeps on that floor
  // (without the thin-structure boost: at this fixed threshold it adds the
  // floor's fine speckle, which the controller would answer with a higher one).
  const Sequence seq = Sequence::open(test::generated("white_wall", 12, 640, 480));
  const RectifiedGeometry& g = seq.geometry();
  std::vector<PoseSample> truth;
  for (const auto& s : seq.ground_truth()) truth.push_back({s.t, s.T_world_body});
  EdgeParams weak;
  weak.high_threshold = 1.5, weak.low_threshold = 0.75, weak.line_boost = 0;
  const double along = along_track_on_true_depths(seq, weak, TrackerParams{}, [&](Timestamp a, Timestamp b) {
    MotionPrior p;  // the true rotation, held as a gyro's; wheels 3 % short
    p.source = MotionPrior::Source::odometry;
    p.gyro = true;
    p.rotation_sigma = TrackerParams{}.gyro_rotation_sigma;
    p.T_new_current = g.T_B_C.inverse() * interpolate_pose(truth, b)->inverse() * *interpolate_pose(truth, a) * g.T_B_C;
    p.T_new_current.translation() *= 0.97;
    return p;
  });
  std::cout << "tracked / true translation along the motion: " << along << "\n";
  EXPECT_NEAR(along, 1.0, 0.005);
}
