#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fixtures.hpp"
#include "host/io/csv.hpp"
#include "host/io/sequence.hpp"
#include "tools/io/pfm.hpp"
#include "tools/synth/render.hpp"
#include "tools/synth/scenes.hpp"
#include "tools/synth/sensors.hpp"
#include "tools/synth/sequence_writer.hpp"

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

TEST(Synth, StopsTurnsAndReversingKeepTheMotionConsistent) {
  synth::TrajectoryParams p;
  p.speed = 0.5, p.duration_s = 12;
  using K = synth::MotionEvent::Kind;
  p.events = {{K::stop, 1.0, 2.5, 0, 0.5}, {K::turn, 4.0, 3.0, 40, 0.5}, {K::reverse, 8.0, 2.0, 0, 0.5}};
  const synth::Trajectory path(p);
  // Standing still on a stop's hold: no speed, no shake, no turning, the same pose.
  EXPECT_EQ(path.speed(2.0), 0.0);
  EXPECT_LT(path.angular_velocity_body(2.0).norm(), 1e-12);
  EXPECT_LT((path.T_world_body(1.6).translation() - path.T_world_body(2.9).translation()).norm(), 1e-9);
  // The turn on the spot: the heading changes by its 40 degrees while the position stays.
  const auto heading = [&](double t) {
    const Eigen::Vector3d x = path.T_world_body(t).linear().col(0);
    return std::atan2(x.y(), x.x());
  };
  EXPECT_NEAR(heading(6.5) - heading(4.5), 40 * M_PI / 180, 1e-9);
  EXPECT_LT((path.T_world_body(4.6).translation() - path.T_world_body(6.4).translation()).norm(), 1e-9);
  // Reversing: the body moves backwards along its own x axis.
  const Eigen::Isometry3d T = path.T_world_body(9.0);
  EXPECT_LT(T.linear().col(0).dot(path.velocity_world(9.0)), -0.3);
  // Everywhere, velocity, acceleration and body rates are the poses' derivatives (what the IMU integrates).
  const double h = 1e-4;
  for (double t = 0.3; t < 11.7; t += 0.137) {
    const Eigen::Vector3d v =
        (path.T_world_body(t + h).translation() - path.T_world_body(t - h).translation()) / (2 * h);
    EXPECT_LT((v - path.velocity_world(t)).norm(), 1e-5) << "t = " << t;
    const Eigen::Vector3d a = (path.velocity_world(t + h) - path.velocity_world(t - h)) / (2 * h);
    EXPECT_LT((a - path.acceleration_world(t)).norm(), 1e-4) << "t = " << t;
    const Eigen::Matrix3d dR = path.T_world_body(t - h).linear().transpose() * path.T_world_body(t + h).linear();
    const Eigen::AngleAxisd w(dR);
    EXPECT_LT((w.angle() * w.axis() / (2 * h) - path.angular_velocity_body(t)).norm(), 1e-5) << "t = " << t;
  }
  p.events.push_back({K::stop, 9.5, 1.0, 0, 0.5});
  EXPECT_THROW(synth::Trajectory{p}, std::invalid_argument) << "overlapping events";
}

TEST(Synth, ImagingTurnsRadianceIntoACamerasImage) {
  cv::Mat1f radiance(120, 160, 100.0f);
  const cv::Mat1f dim(120, 160, 30.0f);
  synth::Imaging plain;
  plain.read_noise = 0, plain.shot_noise = 0;
  const cv::Mat1b flat = synth::expose(radiance, 1.0, plain, 1);
  EXPECT_EQ(cv::norm(flat, cv::Mat1b(120, 160, uchar(100)), cv::NORM_INF), 0);
  // A response curve of gamma 2.2 lifts the mid greys; the auto-exposure still finds its target mean.
  synth::Imaging bent = plain;
  bent.gamma = 2.2;
  EXPECT_GT(cv::mean(synth::expose(radiance, 1.0, bent, 1))[0], 150);
  EXPECT_NEAR(cv::mean(synth::expose(radiance, synth::exposure_gain(radiance, bent), bent, 1))[0], 110, 1.0);
  EXPECT_NEAR(cv::mean(synth::expose(dim, synth::exposure_gain(dim, bent), bent, 1))[0], 110, 1.0);
  // Vignetting darkens the corners, not the centre.
  synth::Imaging lens = plain;
  lens.vignetting = 0.4;
  const cv::Mat1b v = synth::expose(radiance, 1.0, lens, 1);
  EXPECT_NEAR(v(60, 80), 100, 1);
  EXPECT_NEAR(v(0, 0), 60, 1);
  // Noise: read noise of 2 grey levels shows as such.
  synth::Imaging noisy = plain;
  noisy.read_noise = 2;
  cv::Scalar mean, sd;
  cv::meanStdDev(synth::expose(radiance, 1.0, noisy, 1), mean, sd);
  EXPECT_NEAR(sd[0], 2.0, 0.15);
}

TEST(Synth, ValidationSetNamesTheMissingPhotograph) {
  try {
    synth::validation_set({test::scratch("no_photos")});
    FAIL() << "no photographs: must not build";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("building.jpg"), std::string::npos) << e.what();
  }
  // With every photograph there (any image will do), every entry is a scene the generator knows.
  const fs::path dir = test::scratch("photos");
  for (const char* name : {"building.jpg", "home.jpg", "baboon.jpg", "fruits.jpg", "graf1.png", "leuvenA.jpg", "board.jpg",
                           "aero1.jpg", "stuff.jpg", "box_in_scene.png", "rubberwhale1.png", "basketball1.png",
                           "squirrel_cls.jpg", "starry_night.jpg", "messi5.jpg", "1403715273262142976.png", "aloeL.jpg"})
    fs::copy_file(test::data_dir() / "middlebury-aloe" / "aloeL.jpg", dir / name);
  const auto set = synth::validation_set({dir});
  EXPECT_GE(set.size(), 12u);
  for (const auto& e : set) {
    const synth::SceneSpec spec = synth::make_scene(e.options.scene, e.options.seed, e.options.variant);
    EXPECT_FALSE(spec.description.empty()) << e.name;
    EXPECT_NO_THROW(synth::Trajectory{spec.motion}) << e.name;
  }
}
