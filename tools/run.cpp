#include "tools/run.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>

#include "host/build_config.hpp"
#include "host/estimation/motion_prior.hpp"
#include "host/pipeline/config.hpp"
#include "host/pipeline/sequence_feed.hpp"
#include "tools/io/results.hpp"

namespace thinobs::cli {
namespace fs = std::filesystem;

namespace {

nlohmann::json per_frame(const StereoOutcomes& sum, double frames) {
  return {{"no_candidate", sum.no_candidate / frames}, {"over_listed", sum.over_listed / frames},
          {"unlike", sum.unlike / frames},             {"ambiguous", sum.ambiguous / frames},
          {"measured", sum.measured / frames}};
}

nlohmann::json counts_json(const StreamCounts& c) {
  return {{"kept", c.kept}, {"reordered", c.reordered}, {"dropped", c.dropped}, {"gaps", c.gaps}};
}

// A stage's time over the frames: median, 95th percentile and maximum [ms].
nlohmann::json spread(std::vector<double> ms) {
  if (ms.empty()) return nullptr;
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double q) { return ms[static_cast<std::size_t>(std::lround(q * static_cast<double>(ms.size() - 1)))]; };
  return {{"median", at(0.5)}, {"p95", at(0.95)}, {"max", ms.back()}};
}

// The configuration as summary.json holds it: config_yaml's sections and
// keys, numbers as numbers.
nlohmann::json configuration_json(const DetectorConfig& config) {
  std::function<nlohmann::json(const YAML::Node&)> convert = [&](const YAML::Node& n) -> nlohmann::json {
    if (n.IsMap()) {
      nlohmann::json o = nlohmann::json::object();
      for (const auto& kv : n) o[kv.first.as<std::string>()] = convert(kv.second);
      return o;
    }
    const std::string text = n.as<std::string>();
    char* end = nullptr;
    const long long i = std::strtoll(text.c_str(), &end, 10);
    if (!text.empty() && end == text.c_str() + text.size()) return i;
    const double v = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size()) return v;
    return text;
  };
  return convert(YAML::Load(config_yaml(config)));
}

std::vector<CloudPoint> transformed(std::vector<CloudPoint> points, const Eigen::Isometry3d& T) {
  for (CloudPoint& c : points) {
    const Eigen::Vector3d p = T * Eigen::Vector3d(c.x, c.y, c.z);
    c.x = static_cast<float>(p.x()), c.y = static_cast<float>(p.y()), c.z = static_cast<float>(p.z());
  }
  return points;
}

// The files of frame r that the run's choice names (the dense maps at the
// frames it names), and what the overlay needs.
FrameProducts frame_products(const FrameResult& r, const ResultFrame& row, const cv::Mat1b& left, const Sequence& seq,
                             const RunOptions& opt, const std::vector<PoseSample>& world_poses) {
  const OutputChoice& choice = opt.outputs;
  const RectifiedGeometry& g = seq.geometry();
  const bool dense = choice.dense == OutputChoice::Dense::all ||
                     (choice.dense == OutputChoice::Dense::ground_truth && fs::exists(seq.gt_disparity_file(r.t)));
  FrameProducts products;
  const float max_sigma = static_cast<float>(opt.config.output_sigma_px);
  if (dense || choice.overlays_drawn()) dense_maps(r, g, max_sigma, products.disparity, products.sigma);
  if (choice.obstacle || choice.overlays_drawn()) products.obstacle = obstacle_mask(r, g);
  if (choice.overlays_drawn())
    products.overlay = draw_overlay(left, products.disparity, products.obstacle, row,
                                    overlay_legend(seq, g.disparity_scale() / opt.config.volume.z_min, r.t));
  if (!dense) products.disparity.release(), products.sigma.release();
  if (!choice.obstacle) products.obstacle.release();
  if (choice.edges) products.edges = &r.edges, products.disparity_per_inverse_depth = g.disparity_scale();
  if (choice.cloud) {
    products.cloud_camera = camera_cloud(r, g, max_sigma, opt.config.volume.z_max);
    const std::optional<Eigen::Isometry3d> T_world_body = interpolate_pose(world_poses, r.t);
    products.has_world_cloud = T_world_body.has_value();
    if (T_world_body) products.cloud_world = transformed(products.cloud_camera, *T_world_body * g.T_B_C);
  }
  return products;
}

}  // namespace

int run_detector(const Sequence& seq, const fs::path& out, RunOptions opt, const std::function<void(int, int)>& progress) {
  std::string volume_source = "configuration";
  if (!opt.volume_from_config && seq.volume()) {
    opt.config.volume = *seq.volume();
    volume_source = "gt/volume.yaml";
  }
  const RectifiedGeometry& g = seq.geometry();
  // Mono has no scale of its own: it takes it from the odometry. An IMU alone
  // would need its accelerations integrated, which drift within seconds.
  if (opt.config.mode == Mode::mono && seq.odometry().size() < 2)
    throw InputError::at(seq.dir() / "mav0" / "odom0" / "data.csv", 0,
                         "mono mode needs odometry for its metric scale (none in this sequence): use --mode stereo");
  if (opt.config.mode == Mode::stereo && !seq.stereo())
    throw InputError::at(seq.dir() / "mav0" / "cam1", 0, "stereo mode needs the right camera (none in this sequence): use --mode mono");
  if (opt.config.mode == Mode::stereo)
    if (const auto problem = rig_problem(opt.config, g)) throw InputError::at(seq.dir() / "mav0" / "cam1" / "sensor.yaml", 0, *problem);
  StreamingDetector detector = streaming_detector_for(seq, opt.config, opt.report);
  SequenceFeed feed(seq);
  if (seq.left_camera().rate_hz > 0) opt.outputs.video_fps = seq.left_camera().rate_hz;
  ResultsWriter writer(out, opt.outputs, {g.width, g.height});
  // The world frame of cloud_world/: the ground truth's where there is one (a
  // map to inspect), else the odometry's (what the robot knows).
  struct {
    std::vector<PoseSample> poses;
    std::string source;
  } world;
  for (const auto& s : seq.ground_truth()) world.poses.push_back({s.t, s.T_world_body});
  world.source = world.poses.empty() ? (seq.odometry().empty() ? "none" : "odometry") : "ground truth";
  if (world.poses.empty()) world.poses = seq.odometry();
  StageTimes sum;
  StereoOutcomes stereo_new, stereo_propagated;  // summed over the frames
  int written = 0, skipped = 0, lost = 0, unreliable = 0;
  std::map<std::string, int> blind;  // frames by what made them blind
  // The first frame of each blind stretch and the frame that ends it go to
  // the command line: an engineer must see when only the sonars watched.
  Blindness was = Blindness::none;
  const auto report_blindness = [&](std::size_t i, Timestamp t, const FrameResult& f) {
    if (f.blind == was) return;
    if (f.blind != Blindness::none)
      opt.report.warning("frame " + std::to_string(i) + " (" + std::to_string(t) + "): vision blind (" + blindness_name(f.blind) +
                 "); only the sonars watch");
    else
      opt.report.warning("frame " + std::to_string(i) + " (" + std::to_string(t) + "): vision back");
    was = f.blind;
  };
  std::optional<Timestamp> previous;
  // Motion against the ground truth, when the sequence has one: per-step
  // translation error, and the drift of the chained poses at the end. Beside
  // it the same drift of the priors alone (odometry with the gyro's raw
  // rotation): whether the edges made the motion better or worse. A step
  // without odometry takes what it lacks from the previous prior step
  // (completed_prior, as the detector does from its tracked one).
  std::vector<PoseSample> truth;
  for (const auto& g_state : seq.ground_truth()) truth.push_back({g_state.t, g_state.T_world_body});
  double step_error = 0, travelled = 0;
  int steps = 0;
  Eigen::Isometry3d chained = Eigen::Isometry3d::Identity(), chained_truth = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d chained_prior = Eigen::Isometry3d::Identity(), last_prior_step = Eigen::Isometry3d::Identity();
  double last_prior_dt = 0;
  int prior_steps_filled = 0;
  std::vector<StageTimes> frame_ms;  // each frame's, for their spread
  FrameResult r;  // reused: its edge buffer is kept from frame to frame
  for (std::size_t i = 0; i < seq.frame_count(); ++i) {
    const auto frame = seq.load(i);
    if (!frame) {
      ++skipped;
      continue;
    }
    feed.feed_until(frame->t, detector);
    detector.process(frame->t, frame->left, opt.config.mode == Mode::stereo ? frame->right : cv::Mat1b(), r);
    report_blindness(i, frame->t, r);
    if (previous && r.used()) {
      const auto b0 = interpolate_pose(truth, *previous), b1 = interpolate_pose(truth, frame->t);
      if (b0 && b1) {
        const Eigen::Isometry3d gt = g.T_B_C.inverse() * b1->inverse() * *b0 * g.T_B_C;  // p_new = gt p_previous
        step_error += (r.T_new_previous.translation() - gt.translation()).norm();
        travelled += gt.translation().norm();
        chained = r.T_new_previous * chained;
        chained_truth = gt * chained_truth;
        const double dt = (frame->t - *previous) * 1e-9;
        last_prior_step = completed_prior(detector.last_prior(), last_prior_step, last_prior_dt, dt).T_new_current;
        last_prior_dt = dt;
        chained_prior = last_prior_step * chained_prior;
        if (!detector.last_prior() || !detector.last_prior()->metric()) ++prior_steps_filled;
        ++steps;
      }
    }
    if (r.used()) previous = frame->t;  // a frozen frame's motion goes into the next frame's prior

    const ResultFrame row = result_row(r);
    const FrameProducts products = frame_products(r, row, frame->left, seq, opt, world.poses);
    writer.write(row, products);
    frame_ms.push_back(r.ms);
    sum.edges += r.ms.edges, sum.distance += r.ms.distance, sum.tracking += r.ms.tracking, sum.stereo += r.ms.stereo;
    sum.temporal += r.ms.temporal;
    sum.mapping += r.ms.mapping, sum.labelling += r.ms.labelling, sum.total += r.ms.total;
    lost += r.tracking_lost;
    unreliable += r.tracking_unreliable;
    if (r.blind != Blindness::none) ++blind[blindness_name(r.blind)];
    stereo_new += r.stereo_new, stereo_propagated += r.stereo_propagated;
    ++written;
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(seq.frame_count()));
  }
  const double n = std::max(1, written);
  // In the first frame's camera axes (x right, y down, z forward): whether it is along the track or across it.
  const Eigen::Vector3d end_error = chained.inverse().translation() - chained_truth.inverse().translation();
  const double end_drift = end_error.norm();
  const double prior_end_drift = (chained_prior.inverse().translation() - chained_truth.inverse().translation()).norm();
  const auto stage_spread = [&](double StageTimes::*stage) {
    std::vector<double> ms;
    for (const StageTimes& t : frame_ms) ms.push_back(t.*stage);
    return spread(std::move(ms));
  };
  writer.write_summary({
      {"method", "thinobs"},
      {"version", THINOBS_VERSION},
      {"commit", THINOBS_GIT_COMMIT},
      {"configuration", configuration_json(opt.config)},
      {"mode", opt.config.mode == Mode::stereo ? "stereo" : "mono"},
      {"backend", detector.detector().backend().name()},
      {"device", detector.detector().backend().device()},
      {"sequence", seq.dir().string()},
      {"frames_written", written},
      {"frames_skipped", skipped + seq.dropped_rows()},
      {"tracking_lost_frames", lost},
      {"tracking_unreliable_frames", unreliable},
      {"blind_frames", blind},
      {"stereo_edges_per_frame", opt.config.mode == Mode::stereo
                                     ? nlohmann::json{{"new", per_frame(stereo_new, n)}, {"propagated", per_frame(stereo_propagated, n)}}
                                     : nlohmann::json(nullptr)},
      {"ms_per_frame",
       {{"edges", sum.edges / n},
        {"distance", sum.distance / n},
        {"tracking", sum.tracking / n},
        {"propagation", sum.mapping / n},
        {"temporal", sum.temporal / n},
        {"stereo", sum.stereo / n},
        {"labelling", sum.labelling / n},
        {"total", sum.total / n}}},
      {"ms_spread",
       {{"edges", stage_spread(&StageTimes::edges)},
        {"distance", stage_spread(&StageTimes::distance)},
        {"tracking", stage_spread(&StageTimes::tracking)},
        {"propagation", stage_spread(&StageTimes::mapping)},
        {"temporal", stage_spread(&StageTimes::temporal)},
        {"stereo", stage_spread(&StageTimes::stereo)},
        {"labelling", stage_spread(&StageTimes::labelling)},
        {"total", stage_spread(&StageTimes::total)}}},
      {"fps", sum.total > 0 ? 1000.0 * written / sum.total : 0.0},
      {"motion",
       steps ? nlohmann::json{{"steps", steps},
                              {"travelled_m", travelled},
                              {"step_translation_error_share", step_error / travelled},
                              {"end_drift_m", end_drift},
                              {"end_error_xyz_m", {end_error.x(), end_error.y(), end_error.z()}},
                              {"end_drift_share", end_drift / travelled},
                              {"prior_end_drift_share", prior_end_drift / travelled},
                              {"prior_steps_without_odometry", prior_steps_filled}}
             : nlohmann::json(nullptr)},
      {"samples", {{"imu", counts_json(detector.priors().imu_counts())}, {"odometry", counts_json(detector.priors().odometry_counts())}}},
      {"volume", volume_json(opt.config.volume, volume_source)},
      {"cloud_world_frame", opt.outputs.cloud ? nlohmann::json(world.source) : nlohmann::json(nullptr)},
  });
  return written;
}

}  // namespace thinobs::cli
