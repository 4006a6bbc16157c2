#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fixtures.hpp"
#include "host/io/csv.hpp"
#include "host/io/pfm.hpp"
#include "host/io/sequence.hpp"
#include "tools/synth/render.hpp"
#include "tools/synth/scenes.hpp"
#include "tools/synth/sensors.hpp"

using namespace thinobs;
namespace fs = std::filesystem;

namespace {

// Mean |left - right(x - d) / gain| over pixels away from depth edges and thin obstacles.
double warp_error(const cv::Mat1b& left, const cv::Mat1b& right, const cv::Mat1f& gt, const cv::Mat1b& mask, double shift) {
  cv::Mat1f dmax, dmin;
  cv::dilate(gt, dmax, cv::Mat::ones(7, 7, CV_8U));
  cv::erode(gt, dmin, cv::Mat::ones(7, 7, CV_8U));
  cv::Mat1b near_thin;
  cv::dilate(mask, near_thin, cv::Mat::ones(9, 9, CV_8U));
  double sum = 0;
  int n = 0;
  for (int y = 0; y < gt.rows; ++y)
    for (int x = 0; x < gt.cols; ++x) {
      const float d = gt(y, x) + static_cast<float>(shift);
      if (!(gt(y, x) > 0) || dmax(y, x) - dmin(y, x) > 0.5f || near_thin(y, x)) continue;
      const float xr = x - d;
      if (xr < 0 || xr > gt.cols - 2) continue;
      const int x0 = static_cast<int>(xr);
      const float a = xr - x0;
      const double r = (right(y, x0) * (1 - a) + right(y, x0 + 1) * a) / 1.03;
      sum += std::abs(left(y, x) - r);
      ++n;
    }
  return n > 1000 ? sum / n : 1e9;
}

synth::Scene without_thin(synth::Scene scene) {
  auto& o = scene.objects;
  o.erase(std::remove_if(o.begin(), o.end(), [](const synth::Object& x) { return x.role == synth::Role::thin; }), o.end());
  return scene;
}

// A cable scene with a pinned thickness and a dark cable, two seconds long.
synth::SceneSpec dark_cable(std::uint64_t seed, double thickness_mm) {
  synth::SceneVariant v;
  v.thickness_mm = thickness_mm;
  v.contrast = synth::Contrast::dark;
  synth::SceneSpec spec = synth::make_scene("cable", seed, v);
  spec.motion.duration_s = 2;
  return spec;
}

synth::ViewRender render(const synth::Scene& scene, const synth::Trajectory& path, const synth::CameraRig& rig, double t) {
  return synth::render_view(scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_left; }, t, {}, true);
}

}  // namespace

TEST(Synth, RightViewWarpedByTheDisparityReproducesTheLeft) {
  const fs::path dir = test::generated("multi_wire", 3);
  const Sequence s = Sequence::open(dir);
  const auto f = s.load(2);
  ASSERT_TRUE(f);
  const cv::Mat1f gt = pfm::read(s.gt_disparity_file(f->t));
  const cv::Mat1b mask = cv::imread(s.gt_obstacle_file(f->t).string(), cv::IMREAD_GRAYSCALE);
  const double exact = warp_error(f->left, f->right, gt, mask, 0.0);
  const double off = warp_error(f->left, f->right, gt, mask, 1.0);
  EXPECT_LT(exact, 3.5) << "sensor noise is about 2 grey levels a pixel";
  EXPECT_GT(off, 1.3 * exact) << "a disparity one pixel off must be visibly worse";
}

TEST(Synth, ObstacleMaskLiesOnTheRenderedWire) {
  const synth::SceneSpec spec = dark_cable(9, 8);
  const synth::Trajectory path(spec.motion);
  const auto rig = synth::CameraRig::ground_robot(320, 240);
  const auto with = render(spec.scene, path, rig, 1.5);
  const auto without = render(without_thin(spec.scene), path, rig, 1.5);
  const cv::Mat1b mask = with.thin_coverage >= synth::kMaskCoverage;
  ASSERT_GT(cv::countNonZero(mask), 100);
  int changed = 0;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      if (mask(y, x) && std::abs(with.radiance(y, x) - without.radiance(y, x)) > 5) ++changed;
  EXPECT_GT(changed, 0.9 * cv::countNonZero(mask)) << "mask pixels show the wire";
  // Away from the wire nothing changes but for the finer supersampling next to it
  // (also where its ends pass inside the walls).
  cv::Mat1b near;
  cv::dilate(with.thin_coverage > 0, near, cv::Mat::ones(7, 7, CV_8U));
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      if (near(y, x)) continue;
      ASSERT_NEAR(with.radiance(y, x), without.radiance(y, x), 0.5) << "away from the wire at " << x << "," << y;
    }
}

TEST(Synth, SubPixelWireShowsAsAFaintLine) {
  const synth::SceneSpec spec = dark_cable(4, 2);
  const synth::Trajectory path(spec.motion);
  const auto rig = synth::CameraRig::ground_robot(320, 240);
  const auto far = render(spec.scene, path, rig, 0.0);  // 2 mm at about 2 m: a quarter of a pixel
  double max_cov = 0;
  cv::minMaxLoc(far.thin_coverage, nullptr, &max_cov);
  EXPECT_GT(max_cov, 0.05);
  EXPECT_LT(max_cov, 0.5) << "thinner than a pixel";
  const auto without = render(without_thin(spec.scene), path, rig, 0.0);
  int darker = 0, covered = 0;
  for (int y = 0; y < far.radiance.rows; ++y)
    for (int x = 0; x < far.radiance.cols; ++x)
      if (far.thin_coverage(y, x) > 0.1) {
        ++covered;
        if (far.radiance(y, x) < without.radiance(y, x) - 2) ++darker;
      }
  ASSERT_GT(covered, 50);
  EXPECT_GT(darker, 0.8 * covered);
}

TEST(Synth, IntegratedGyroReproducesTheGroundTruthRotation) {
  for (const bool noise : {false, true}) {
    const fs::path dir = test::generated("branch", 41, 320, 240, 3, noise);
    const Sequence s = Sequence::open(dir);
    const auto& imu = s.imu();
    const auto& gt = s.ground_truth();
    ASSERT_EQ(imu.size(), gt.size());
    Eigen::Matrix3d R = gt.front().T_world_body.linear();
    for (std::size_t k = 0; k + 1 < imu.size(); ++k) {
      const double dt = (imu[k + 1].t - imu[k].t) * 1e-9;
      // Bias known from the ground truth; what remains is the white noise.
      const Eigen::Vector3d w = 0.5 * (imu[k].gyro + imu[k + 1].gyro) - 0.5 * (gt[k].gyro_bias + gt[k + 1].gyro_bias);
      R = R * Eigen::AngleAxisd(w.norm() * dt, w.norm() > 0 ? w.normalized() : Eigen::Vector3d::UnitX()).toRotationMatrix();
    }
    const double err = Eigen::AngleAxisd(R.transpose() * gt.back().T_world_body.linear()).angle();
    EXPECT_LT(err, noise ? 2e-3 : 2e-4) << (noise ? "noisy" : "ideal") << " IMU";
    if (!noise) {  // and the accelerometer gives the velocity change
      Eigen::Vector3d v = gt.front().velocity;
      for (std::size_t k = 0; k + 1 < imu.size(); ++k) {
        const double dt = (imu[k + 1].t - imu[k].t) * 1e-9;
        const Eigen::Vector3d a0 = gt[k].T_world_body.linear() * imu[k].accel + Eigen::Vector3d(0, 0, -9.81);
        const Eigen::Vector3d a1 = gt[k + 1].T_world_body.linear() * imu[k + 1].accel + Eigen::Vector3d(0, 0, -9.81);
        v += 0.5 * (a0 + a1) * dt;
      }
      EXPECT_LT((v - gt.back().velocity).norm(), 5e-3);
    }
  }
}

TEST(Synth, SonarRangesMatchTheGeometry) {
  const fs::path dir = test::generated("white_wall", 40);
  const Sequence s = Sequence::open(dir);
  // Rebuild the scene and path the generator used.
  synth::SceneSpec spec = synth::make_scene("white_wall", 5, {});
  spec.motion.duration_s = 39 / 20.0;
  const synth::Trajectory path(spec.motion);
  double wall_x = 0, left_wall_y = 0;
  for (const auto& o : spec.scene.objects)
    if (o.kind == synth::Object::Kind::plane) {
      if (o.plane.normal.x() < -0.5) wall_x = o.plane.point.x();
      if (o.plane.normal.y() < -0.5) left_wall_y = o.plane.point.y();
    }
  const SonarRing& ring = *s.sonar_ring();
  const Timestamp t0 = s.timestamp(0);
  int checked = 0;
  for (const auto& r : s.sonar()) {
    const Eigen::Isometry3d T = path.T_world_body((r.t - t0) * 1e-9);
    for (const int i : {0, 2}) {  // ahead, and 80 degrees to the left
      const double yaw = ring.yaw_deg[i] * M_PI / 180;
      const Eigen::Vector3d o = T * Eigen::Vector3d(ring.ring_radius * std::cos(yaw), ring.ring_radius * std::sin(yaw), ring.height);
      const Eigen::Vector3d d = T.linear() * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
      const double expected = i == 0 ? (wall_x - o.x()) / d.x() : (left_wall_y - o.y()) / d.y();
      ASSERT_FALSE(std::isnan(r.range_m[i]));
      EXPECT_NEAR(r.range_m[i], expected, 0.05) << "sonar " << i << " at " << r.t;
      ++checked;
    }
  }
  EXPECT_GT(checked, 40);
}

TEST(Synth, SonarsDoNotSeeThinObstacles) {
  synth::SceneSpec spec = synth::make_scene("pole", 2, {});
  const synth::Trajectory path(spec.motion);
  const SonarRing ring = synth::default_sonar_ring();
  const synth::Scene walls_only = without_thin(spec.scene);
  const Eigen::Isometry3d T = path.T_world_body(1.0);
  for (int i = 0; i < ring.count(); ++i) {
    const double a = synth::sonar_range(spec.scene, T, ring, i), b = synth::sonar_range(walls_only, T, ring, i);
    EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << i;
  }
}

TEST(Synth, GroundTruthFramesFollowTheApproach) {
  const fs::path dir = test::generated("cable", 0, 320, 240, 8);
  const Sequence s = Sequence::open(dir);
  const auto& rows = s.gt_frames();
  ASSERT_GE(rows.size(), 40u);
  EXPECT_FALSE(rows.front().obstacle_in_volume) << "the cable starts beyond z_max";
  EXPECT_TRUE(rows.back().obstacle_in_volume) << "and ends inside S";
  EXPECT_LT(rows.back().nearest_obstacle_m, rows.front().nearest_obstacle_m - 0.5);
  int in_volume = 0;
  for (const auto& r : rows) in_volume += r.obstacle_in_volume;
  EXPECT_GT(in_volume, 5);
  // Mask pixels in the last frame back-project into S.
  const cv::Mat1f gt = pfm::read(s.gt_disparity_file(rows.back().t));
  const cv::Mat1b mask = cv::imread(s.gt_obstacle_file(rows.back().t).string(), cv::IMREAD_GRAYSCALE);
  int inside = 0, total = 0;
  for (int y = 0; y < gt.rows; ++y)
    for (int x = 0; x < gt.cols; ++x)
      if (mask(y, x)) {
        ++total;
        inside += s.volume()->contains(s.geometry().back_project(x, y, s.geometry().disparity_to_depth(gt(y, x))));
      }
  EXPECT_GT(total, 100);
  EXPECT_GT(inside, total / 10);
}

TEST(Synth, SameSeedSameSequence) {
  const fs::path a = test::scratch("det_a"), b = test::scratch("det_b");
  synth::SynthOptions o;
  o.scene = "catenary";
  o.seed = 42;
  o.width = 160, o.height = 120;
  o.frames = 2;
  synth::write_sequence(o, a);
  synth::write_sequence(o, b);
  for (const char* f : {"mav0/imu0/data.csv", "mav0/sonar0/data.csv", "mav0/odom0/data.csv", "gt/frames.csv"}) {
    std::ifstream fa(a / f), fb(b / f);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(fa), {}), std::string(std::istreambuf_iterator<char>(fb), {})) << f;
  }
  const Sequence s = Sequence::open(a);
  const std::string name = std::to_string(s.timestamp(1)) + ".png";
  const cv::Mat ia = cv::imread((a / "mav0/cam1/data" / name).string()), ib = cv::imread((b / "mav0/cam1/data" / name).string());
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0);
}

TEST(Synth, EveryListedKindRenders) {
  for (const auto& k : synth::scene_kinds()) {
    const synth::SceneSpec spec = synth::make_scene(k.name, 1, {});
    EXPECT_GE(spec.frames, 40) << k.name;
    EXPECT_LE(spec.frames, 120) << k.name;
    const synth::Trajectory path(spec.motion);
    const auto rig = synth::CameraRig::ground_robot(64, 48);
    const auto v = render(spec.scene, path, rig, 0.5);
    double lo = 0, hi = 0;
    cv::minMaxLoc(v.radiance, &lo, &hi);
    EXPECT_GT(hi - lo, 5) << k.name << " renders an image with content";
  }
  EXPECT_THROW(synth::make_scene("no_such_scene", 1, {}), std::invalid_argument);
}
