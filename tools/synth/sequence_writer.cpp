#include "tools/synth/sequence_writer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "host/io/csv.hpp"
#include "host/io/sensor_yaml.hpp"
#include "host/report.hpp"
#include "tools/io/pfm.hpp"

namespace thinobs::synth {
namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {

constexpr Timestamp kStartTime = 1'000'000'000'000'000'000;  // ns of trajectory time 0
constexpr double kFrameRate = 20.0;

// Points along every thin obstacle's centre line, 5 mm apart, in the world frame.
std::vector<Vector3d> thin_points(const Scene& scene) {
  std::vector<Vector3d> pts;
  for (const auto& o : scene.objects) {
    if (o.role != Role::thin || o.kind != Object::Kind::cylinder) continue;
    const Vector3d a = o.cylinder.p0, b = o.cylinder.p1;
    const int n = std::max(1, static_cast<int>((b - a).norm() / 0.005));
    for (int i = 0; i <= n; ++i) pts.push_back(a + (b - a) * (double(i) / n));
  }
  return pts;
}

}  // namespace

FrameTruth frame_truth(const ViewRender& left, const Scene& scene, const CameraRig& rig,
                       const Eigen::Isometry3d& T_world_cam, const Volume& volume, Timestamp t) {
  FrameTruth ft;
  ft.row.t = t;
  ft.disparity.create(left.depth.size());
  ft.obstacle.create(left.depth.size());
  double nearest_thin = 1e30, nearest_any = 1e30;
  for (int y = 0; y < left.depth.rows; ++y)
    for (int x = 0; x < left.depth.cols; ++x) {
      const float z = left.depth(y, x);
      const auto role = static_cast<Role>(left.role(y, x));
      const bool thin = left.thin_coverage(y, x) >= kMaskCoverage;
      ft.obstacle(y, x) = thin ? 255 : 0;
      ft.disparity(y, x) = z > 0 ? static_cast<float>(rig.baseline * rig.f / z) : 0.0f;
      if (z <= 0 || role == Role::floor || role == Role::none) continue;
      const Vector3d p((x - rig.cx) * z / rig.f, (y - rig.cy) * z / rig.f, z);
      const double dist = p.norm();
      nearest_any = std::min(nearest_any, dist);
      if (volume.contains(p)) ft.row.anything_in_volume = true;
      if (thin) {
        nearest_thin = std::min(nearest_thin, dist);
        if (volume.contains(p)) ft.row.obstacle_in_volume = true;
      }
    }
  // An obstacle inside S counts even where the camera cannot see it (too close, too low).
  const Eigen::Isometry3d T_cam_world = T_world_cam.inverse();
  for (const Vector3d& w : thin_points(scene))
    if (volume.contains(T_cam_world * w)) ft.row.obstacle_in_volume = true;
  ft.row.anything_in_volume = ft.row.anything_in_volume || ft.row.obstacle_in_volume;
  ft.row.nearest_obstacle_m = nearest_thin < 1e29 ? nearest_thin : kNaN;
  ft.row.nearest_anything_m = nearest_any < 1e29 ? nearest_any : kNaN;
  return ft;
}

int write_sequence(const SynthOptions& opt, const fs::path& out, const Progress& progress) {
  SceneSpec spec = make_scene(opt.scene, opt.seed, opt.variant);
  const int frames = opt.frames > 0 ? opt.frames : spec.frames;
  spec.motion.duration_s = (frames - 1) / kFrameRate;
  const Trajectory path(spec.motion);
  const CameraRig rig = CameraRig::ground_robot(opt.width, opt.height);
  const Volume volume = ground_robot_volume(rig.T_body_left.translation().z());
  const double t_end = spec.motion.duration_s;

  const fs::path mav = out / "mav0";
  for (const char* d : {"cam0/data", "cam1/data", "imu0", "odom0", "sonar0", "state_groundtruth_estimate0"})
    fs::create_directories(mav / d);
  for (const char* d : {"disparity", "obstacle"}) fs::create_directories(out / "gt" / d);

  // Calibration: an ideal, already rectified pair.
  for (int c = 0; c < 2; ++c) {
    PinholeCamera cam;
    cam.width = rig.width, cam.height = rig.height;
    cam.fu = cam.fv = rig.f, cam.cu = rig.cx, cam.cv = rig.cy;
    cam.rate_hz = kFrameRate;
    cam.T_BS = c == 0 ? rig.T_body_left : rig.T_body_right();
    yaml::write_camera(mav / (c == 0 ? "cam0" : "cam1") / "sensor.yaml", cam,
                       std::string("thinobs synthetic ") + (c == 0 ? "left" : "right") + " camera");
  }
  yaml::write_volume(out / "gt" / "volume.yaml", volume);

  // Inertial, odometry, sonar and ground-truth streams.
  ImuNoise imu_noise;
  imu_noise.enabled = opt.imu_noise;
  yaml::write_imu(mav / "imu0" / "sensor.yaml", imu_noise.sensor);
  std::vector<GroundTruthState> truth;
  {
    csv::Writer imu(mav / "imu0" / "data.csv", csv::kImuHeader);
    for (const auto& s : simulate_imu(path, imu_noise, t_end, kStartTime, opt.seed * 31 + 1, &truth))
      imu << std::to_string(s.t) + csv::Writer::fields(s.gyro) + csv::Writer::fields(s.accel);
  }
  {
    csv::Writer gt(mav / "state_groundtruth_estimate0" / "data.csv",
                   "#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],"
                   "v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],b_w_RS_S_y [rad s^-1],"
                   "b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],b_a_RS_S_z [m s^-2]");
    for (const auto& s : truth)
      gt << std::to_string(s.t) + csv::Writer::fields(s.T_world_body) + csv::Writer::fields(s.velocity) + csv::Writer::fields(s.gyro_bias) +
                csv::Writer::fields(s.accel_bias);
  }
  {
    csv::Writer odom(mav / "odom0" / "data.csv", csv::kPoseHeader);
    for (const auto& p : simulate_odometry(path, 50.0, t_end, kStartTime, opt.seed * 31 + 2))
      odom << std::to_string(p.t) + csv::Writer::fields(p.T);
  }
  {
    const SonarRing ring = default_sonar_ring();
    yaml::write_sonar(mav / "sonar0" / "sensor.yaml", ring);
    std::string header = "#timestamp [ns]";
    for (int i = 0; i < ring.count(); ++i) header += ",r_" + std::to_string(i) + " [m]";
    csv::Writer sonar(mav / "sonar0" / "data.csv", header);
    // From half a second before the first frame, so that it has a full window of readings.
    for (const auto& r : simulate_sonar(spec.scene, path, ring, -0.5, t_end, kStartTime, opt.seed * 31 + 3)) {
      std::string row = std::to_string(r.t);
      for (double v : r.range_m) row += "," + csv::Writer::number(v);
      sonar << row;
    }
  }

  // Frames.
  csv::Writer cam0(mav / "cam0" / "data.csv", "#timestamp [ns],filename");
  csv::Writer cam1(mav / "cam1" / "data.csv", "#timestamp [ns],filename");
  csv::Writer gt_frames(out / "gt" / "frames.csv",
                        "#timestamp [ns],obstacle_in_volume,nearest_obstacle_m,anything_in_volume,nearest_anything_m");
  const auto left_pose = [&](double t) { return path.T_world_body(t) * rig.T_body_left; };
  const auto right_pose = [&](double t) { return path.T_world_body(t) * rig.T_body_right(); };
  double gain = 1;
  for (int i = 0; i < frames; ++i) {
    const double t = i / kFrameRate;
    const Timestamp ts = to_timestamp(kStartTime, t);
    const std::string name = std::to_string(ts) + ".png";
    const ViewRender left = render_view(spec.scene, rig, left_pose, t, opt.render, true);
    const ViewRender right = render_view(spec.scene, rig, right_pose, t, opt.render, false);
    // Auto-exposure, set once on the first frame as a camera would lock it:
    // the mean grey level lands near 110.
    if (i == 0) gain = exposure_gain(left.radiance, opt.imaging);
    const std::uint64_t noise_seed = opt.seed * 1000003 + static_cast<std::uint64_t>(i) * 2;
    cv::imwrite((mav / "cam0" / "data" / name).string(), expose(left.radiance, gain, opt.imaging, noise_seed));
    cv::imwrite((mav / "cam1" / "data" / name).string(),
                expose(right.radiance, gain * opt.imaging.right_gain, opt.imaging, noise_seed + 1));
    const FrameTruth ft = frame_truth(left, spec.scene, rig, left_pose(t), volume, ts);
    if (i % std::max(1, opt.gt_every) == 0) {
      pfm::write(out / "gt" / "disparity" / (std::to_string(ts) + ".pfm"), ft.disparity);
      cv::imwrite((out / "gt" / "obstacle" / name).string(), ft.obstacle);
    }
    cam0 << std::to_string(ts) + "," + name;
    cam1 << std::to_string(ts) + "," + name;
    gt_frames << std::to_string(ts) + "," + std::to_string(int(ft.row.obstacle_in_volume)) + "," +
                     csv::Writer::number(ft.row.nearest_obstacle_m) + "," + std::to_string(int(ft.row.anything_in_volume)) +
                     "," + csv::Writer::number(ft.row.nearest_anything_m);
    if (progress) progress(i + 1, frames);
  }
  return frames;
}

namespace {
// What every entry of a set pins.
SynthOptions set_entry_options(const char* scene, std::uint64_t seed, int width, int height, double speed,
                               double thickness_mm) {
  SynthOptions o;
  o.scene = scene;
  o.seed = seed;
  o.width = width, o.height = height;
  o.variant.speed = speed;
  o.variant.thickness_mm = thickness_mm;
  return o;
}
}  // namespace

std::vector<SetEntry> standard_set() {
  struct Row {
    const char* name;
    const char* scene;
    std::uint64_t seed;
    int w, h;
    double speed, thickness_mm;
    Contrast contrast;
    bool blur;
  };
  // Every kind; dark, light and low-contrast obstacles from 2 to 15 mm; slow and fast; two at 1280x720.
  const Row rows[] = {
      {"cable_dark", "cable", 11, 640, 480, 0.5, 6, Contrast::dark, false},
      {"cable_low_contrast", "cable", 12, 640, 480, 0.35, 3, Contrast::low, false},
      {"catenary_light", "catenary", 13, 640, 480, 0.6, 8, Contrast::light, false},
      {"pole_dark", "pole", 14, 640, 480, 0.45, 12, Contrast::dark, false},
      {"pole_thin_low", "pole", 15, 640, 480, 0.3, 2, Contrast::low, false},
      {"branch_dark", "branch", 16, 640, 480, 0.4, 10, Contrast::dark, false},
      {"floor_cord_light", "floor_cord", 17, 640, 480, 0.3, 9, Contrast::light, false},
      {"multi_wire_clutter", "multi_wire", 18, 640, 480, 0.5, 4, Contrast::dark, false},
      {"corridor_empty", "corridor", 19, 640, 480, 0.6, 5, Contrast::dark, false},
      {"white_wall", "white_wall", 20, 640, 480, 0.4, 5, Contrast::dark, false},
      {"catenary_fast_blur", "catenary", 21, 640, 480, 0.8, 5, Contrast::dark, true},
      {"corridor_empty_b", "corridor", 22, 640, 480, 0.3, 5, Contrast::dark, false},
      {"cable_hd", "cable", 23, 1280, 720, 0.5, 3, Contrast::light, false},
      {"branch_hd_low", "branch", 24, 1280, 720, 0.45, 6, Contrast::low, false},
  };
  std::vector<SetEntry> out;
  for (const Row& r : rows) {
    SynthOptions o = set_entry_options(r.scene, r.seed, r.w, r.h, r.speed, r.thickness_mm);
    o.variant.contrast = r.contrast;
    o.render.motion_blur = r.blur;
    out.push_back({r.name, o});
  }
  return out;
}

std::vector<fs::path> default_photo_dirs() {
  return {"/usr/share/doc/opencv-doc/examples/data", "tests/data/euroc-v1-01-excerpt/mav0/cam0/data",
          "tests/data/middlebury-aloe"};
}

std::vector<SetEntry> validation_set(const std::vector<fs::path>& photo_dirs) {
  // Real photographs: outdoor and indoor scenes, objects, a painting, a
  // EuRoC frame and a Middlebury view.
  static const char* const kPhotos[] = {
      "building.jpg",  "home.jpg",          "baboon.jpg",     "fruits.jpg",      "graf1.png",
      "leuvenA.jpg",   "board.jpg",         "aero1.jpg",      "stuff.jpg",       "box_in_scene.png",
      "rubberwhale1.png", "basketball1.png", "squirrel_cls.jpg", "starry_night.jpg", "messi5.jpg",
      "1403715273262142976.png", "aloeL.jpg"};
  std::vector<std::string> photos;
  for (const char* name : kPhotos) {
    std::string found;
    for (const fs::path& d : photo_dirs)
      if (fs::is_regular_file(d / name)) {
        found = (d / name).string();
        break;
      }
    if (found.empty())
      throw InputError::at(name, 0, "validation-set photograph not found in the photo folders (Debian's opencv-doc "
                                    "package has most of them: apt-get install opencv-doc; --photos DIR names others)");
    photos.push_back(found);
  }
  using K = MotionEvent::Kind;
  struct Row {
    const char* name;
    const char* scene;
    std::uint64_t seed;
    int w, h;
    double speed, thickness_mm;
    std::optional<Contrast> contrast;
    std::optional<double> albedo, height_offset;
    bool photos, lamps;
    Imaging imaging;
    bool jitter, blur;
    double exposure_ms;
    std::vector<MotionEvent> events;
    int frames;  // 0: the scene's own count
  };
  // Imaging: read noise, shot noise, mean grey, gamma, vignetting, lens blur, right gain, JPEG quality.
  const Row rows[] = {
      {"cable_6cm_above", "cable", 201, 640, 480, 0.5, 2.7, {}, 0.15, 0.06, true, false,
       {2.0, 0.02, 100, 2.2, 0.35, 0.6, 0.97, 0}, true, false, 12, {}, 0},
      {"cable_5cm_below_jpeg", "cable", 202, 640, 480, 0.6, 4, {}, 0.85, -0.05, true, true,
       {1.5, 0.015, 120, 1.8, 0.2, 0.5, 1.05, 85}, false, false, 12, {}, 0},
      {"cable_low_contrast_dim", "cable", 203, 640, 480, 0.4, 3, Contrast::low, {}, 0.2, false, true,
       {2.5, 0.02, 70, 2.2, 0.3, 0.5, 1.0, 0}, true, false, 12, {}, 0},
      {"cable_9cm_below_hd", "cable", 204, 1280, 720, 0.45, 2, {}, 0.1, -0.09, true, false,
       {1.8, 0.02, 110, 2.2, 0.25, 0.8, 1.02, 0}, true, false, 12, {}, 0},
      {"catenary_fast_blur", "catenary", 205, 640, 480, 0.8, 6, {}, 0.2, {}, true, false,
       {1.5, 0.01, 110, 2.0, 0.2, 0.4, 1.0, 0}, false, true, 20, {}, 0},
      {"fence", "fence", 206, 640, 480, 0.4, 8, Contrast::dark, {}, {}, true, false,
       {1.8, 0.015, 105, 2.2, 0.3, 0.5, 0.98, 0}, true, false, 12, {}, 0},
      {"pole_grey_jpeg", "pole", 207, 640, 480, 0.35, 5, {}, 0.3, {}, false, true,
       {1.5, 0.01, 110, 1.0, 0.15, 0.3, 1.03, 90}, false, false, 12, {}, 0},
      {"branch_photo", "branch", 208, 640, 480, 0.5, 7, {}, 0.25, {}, true, false,
       {2.0, 0.02, 115, 2.2, 0.3, 0.7, 1.0, 0}, true, false, 12, {}, 0},
      {"floor_cord_light", "floor_cord", 209, 640, 480, 0.3, 4, Contrast::light, {}, {}, true, false,
       {1.5, 0.01, 125, 2.2, 0.2, 0.5, 1.04, 0}, false, false, 12, {}, 0},
      {"clutter_hd", "multi_wire", 210, 1280, 720, 0.5, 3, Contrast::dark, {}, {}, true, true,
       {2.0, 0.02, 100, 2.0, 0.25, 0.7, 1.0, 0}, true, false, 12, {}, 0},
      {"corridor_stop_turn_reverse", "corridor", 211, 640, 480, 0.5, 5, {}, {}, {}, true, false,
       {1.8, 0.015, 110, 2.2, 0.3, 0.5, 1.0, 0}, true, false, 12,
       {{K::stop, 1.0, 4.0, 0, 0.5}, {K::turn, 6.0, 4.0, 35, 0.5}, {K::reverse, 11.0, 2.5, 0, 0.5}}, 0},
      {"cable_stop_and_stand", "cable", 212, 640, 480, 0.4, 5, {}, 0.12, 0.12, true, false,
       {1.5, 0.01, 110, 2.2, 0.25, 0.5, 1.0, 0}, false, false, 12,
       {{K::stop, 1.5, 2.5, 0, 0.5}, {K::stop, 5.6, 10.0, 0, 0.6}}, 150},
      {"pole_reverse", "pole", 213, 640, 480, 0.5, 8, {}, 0.7, {}, true, false,
       {2.0, 0.02, 100, 1.8, 0.3, 0.6, 0.97, 0}, true, false, 12, {{K::reverse, 1.8, 2.5, 0, 0.5}}, 0},
      {"corridor_dim_stop_jpeg", "corridor", 214, 640, 480, 0.3, 5, {}, {}, {}, false, true,
       {2.5, 0.02, 80, 1.0, 0.4, 0.5, 1.02, 80}, false, false, 12, {{K::stop, 2.0, 5.0, 0, 0.7}}, 0},
  };
  std::vector<SetEntry> out;
  for (const Row& r : rows) {
    SynthOptions o = set_entry_options(r.scene, r.seed, r.w, r.h, r.speed, r.thickness_mm);
    o.frames = r.frames;
    o.variant.contrast = r.contrast;
    o.variant.obstacle_albedo = r.albedo;
    o.variant.height_offset_m = r.height_offset;
    if (r.photos) o.variant.photos = photos;
    o.variant.lamps = r.lamps;
    o.variant.events = r.events;
    o.imaging = r.imaging;
    o.render.jitter = r.jitter;
    o.render.motion_blur = r.blur;
    o.render.exposure_s = r.exposure_ms / 1000.0;
    out.push_back({r.name, o});
  }
  return out;
}

}  // namespace thinobs::synth
