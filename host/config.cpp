#include "host/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <functional>
#include <iterator>
#include <sstream>
#include <variant>

#include "host/error.hpp"

namespace thinobs {

namespace {

struct Entry {
  const char* section;
  const char* key;
  std::variant<double*, int*> value;
  const char* meaning;
};

std::vector<Entry> entries(DetectorConfig& c) {
  return {
      {"edges", "sigma0", &c.edges.sigma0, "px, the finer Gaussian of the DoG"},
      {"edges", "sigma_ratio", &c.edges.sigma_ratio, "the coarser Gaussian's sigma over sigma0"},
      {"edges", "high_threshold", &c.edges.high_threshold, "grey levels/px: strong edge (start value when controlled)"},
      {"edges", "low_threshold", &c.edges.low_threshold, "grey levels/px: weak edge, kept when linked to a strong one"},
      {"edges", "line_boost", &c.edges.line_boost, "1: a thin structure's flanks (an opposite crossing close by) count 3 times as strong; 0: off"},
      {"edges", "noise_floor_sigmas", &c.edges.noise_floor_sigmas, "... only a crossing this many sigmas of the frame's gradient noise above zero (0: any)"},
      {"threshold", "target_edges", &c.threshold.target_edges, "edges per 640x480 frame the thresholds follow (0: fixed)"},
      {"threshold", "low_over_high", &c.threshold.low_over_high, "the weak threshold as a share of the strong one"},
      {"threshold", "min_high", &c.threshold.min_high, "lowest strong threshold the controller may set"},
      {"threshold", "max_high", &c.threshold.max_high, "highest strong threshold the controller may set"},
      {"threshold", "gain", &c.threshold.gain, "exponent of the correction (count / target)^gain, at most"},
      {"threshold", "min_gain", &c.threshold.min_gain, "the smallest it halves to when the count crosses the target"},
      {"search", "max_angle_deg", &c.search.max_angle_deg, "gradient directions of a match agree within this"},
      {"search", "max_magnitude_ratio", &c.search.max_magnitude_ratio, "gradient magnitudes of a match within this factor"},
      {"tracker", "search_radius_px", &c.tracker.search_radius_px, "a warped edge matches the nearest new edge within this; edges landing within it of the border are not counted"},
      {"tracker", "huber_px", &c.tracker.huber_px, "robust weight: quadratic within, linear beyond"},
      {"tracker", "max_angle_deg", &c.tracker.max_angle_deg, "gradient directions of a tracking match agree within this"},
      {"tracker", "prior_rotation_sigma", &c.tracker.prior_rotation_sigma, "rad: noise of odometry's rotation, no gyro (lambda_w = 1/sigma^2)"},
      {"tracker", "gyro_rotation_sigma", &c.tracker.gyro_rotation_sigma, "rad: noise of a gyro's rotation over a frame, its bias taken out"},
      {"tracker", "learn_gyro_bias", &c.tracker.learn_gyro_bias, "1: learn the gyro's bias from tracking and take it out; 0: the gyro as it is"},
      {"tracker", "gyro_bias_sigma", &c.tracker.gyro_bias_sigma, "rad/s: the gyro's bias expected before any frame is tracked"},
      {"tracker", "gyro_bias_walk", &c.tracker.gyro_bias_walk, "rad/s per sqrt(s): how fast the gyro's bias wanders"},
      {"tracker", "gravity_tilt_sigma", &c.tracker.gravity_tilt_sigma, "rad: noise of the accelerometer's up a frame, the wheels' acceleration out (0: gravity not used)"},
      {"tracker", "accel_tilt_sigma", &c.tracker.accel_tilt_sigma, "rad: the accelerometer's own tilt expected (its bias over g)"},
      {"tracker", "edge_pull_sigma", &c.tracker.edge_pull_sigma, "rad/s: a pull of the edges on pitch and roll that lasts, told from the bias by gravity"},
      {"tracker", "edge_pull_time", &c.tracker.edge_pull_time, "s: how long such a pull lasts"},
      {"tracker", "prior_translation_sigma", &c.tracker.prior_translation_sigma, "m: noise of odometry's translation across its step (lambda_v)"},
      {"tracker", "prior_along_track_sigma", &c.tracker.prior_along_track_sigma, "m: and along its step (wheel radius, slip: the edges measure it)"},
      {"tracker", "depth_noise_correction", &c.tracker.depth_noise_correction, "1: the depths' noise taken out of the tracked translation (no shortening); 0: not"},
      {"tracker", "guess_rotation_sigma", &c.tracker.guess_rotation_sigma, "rad: noise of a constant-velocity rotation (no odometry, no gyro)"},
      {"tracker", "guess_translation_sigma", &c.tracker.guess_translation_sigma, "m: noise of a constant-velocity translation (no odometry)"},
      {"tracker", "effective_edges", &c.tracker.effective_edges, "the edge term counts as at most this many independent matches (0: all)"},
      {"tracker", "max_iterations", &c.tracker.max_iterations, "Levenberg-Marquardt iterations at most"},
      {"tracker", "max_edges", &c.tracker.max_edges, "track with at most this many edges, every k-th of those certain enough (0: all)"},
      {"tracker", "min_matches", &c.tracker.min_matches, "fewer matched edges: tracking is lost, the map restarts"},
      {"tracker", "min_match_share", &c.tracker.min_match_share, "or fewer than this share of the tracked edges"},
      {"mapping", "stereo_min_depth_m", &c.stereo_min_depth_m, "m: nearest depth the stereo search looks at: a new edge searches disparities up to B f / this (0: the volume's z_min)"},
      {"mapping", "stereo_sigma_px", &c.stereo_sigma_px, "px: disparity noise of one clean stereo match"},
      {"mapping", "stereo_row_band", &c.stereo_row_band, "a steep edge's (normal within 45 degrees of the row) stereo candidates include the edges of this many rows above and below"},
      {"mapping", "stereo_max_listed", &c.stereo_max_listed, "stereo candidates compared by grey levels, at most (more: their spread stands)"},
      {"stereo_match", "window_radius", &c.stereo_match.window_radius, "px: the views are compared over (2r + 1)^2 pixels (ZNCC)"},
      {"stereo_match", "equal_merit_factor", &c.stereo_match.equal_merit_factor, "candidates whose 1 - ZNCC is within this factor of the best's ..."},
      {"stereo_match", "equal_merit_floor", &c.stereo_match.equal_merit_floor, "... plus this are of equal merit: their spread is the variance"},
      {"stereo_match", "min_correlation", &c.stereo_match.min_correlation, "a best candidate's ZNCC below this is no match"},
      {"stereo_match", "same_place_px", &c.stereo_match.same_place_px, "px: equal-merit candidates closer than this are one place; several places: no measurement"},
      {"stereo_match", "compare_propagated", &c.stereo_match.compare_propagated, "1: a propagated edge's candidates are compared by grey levels too; 0: only a new edge's"},
      {"mapping", "temporal_sigma_px", &c.temporal_sigma_px, "px: position noise of one clean temporal match"},
      {"mapping", "propagate_match_px", &c.propagate_match_px, "px: a propagated edge takes the new edge within this"},
      {"mapping", "process_sigma", &c.process_sigma, "1/m per frame: inverse-depth noise the motion model leaves out"},
      {"mapping", "min_rho", &c.min_rho, "1/m: farthest depth a new edge is searched at (1/min_rho m)"},
      {"mapping", "max_rho", &c.max_rho, "1/m: nearest depth a new edge is searched at"},
      {"mapping", "min_parallax_px", &c.min_parallax_px, "px: a shorter epipolar segment gives no observation"},
      {"mapping", "min_aperture_cos", &c.min_aperture_cos, "a temporal match's variance grows as 1/cos^2 (edge normal to search line), cos >= this"},
      {"mapping", "stereo_min_aperture_cos", &c.stereo_min_aperture_cos, "the same for a stereo match (the search line is the row)"},
      {"mapping", "temporal_frames", &c.temporal_frames, "stereo: the temporal search looks this many frames back"},
      {"mapping", "temporal_long_frames", &c.temporal_long_frames, "stereo: and twice, four times as far, up to this many frames, for edges that need it"},
      {"mapping", "temporal_max_listed", &c.temporal_max_listed, "stereo: temporal candidates listed, at most; at several places or more than listed: no measurement (0: their mean)"},
      {"mapping", "temporal_min_flow", &c.temporal_min_flow, "px per 1/m: an edge moving less across itself at a baseline takes the next longer one"},
      {"mapping", "track_sigma_px", &c.track_sigma_px, "px: only edges whose disparity sigma is below this carry the pose"},
      {"mapping", "track_min_frames", &c.track_min_frames, "stereo: edges matched in this many frames carry the pose first; the rest fill the tracker's budget"},
      {"mapping", "output_sigma_px", &c.output_sigma_px, "px: edges whose disparity sigma is above this are not written out"},
      {"mono", "initial_rho", &c.mono_initial_rho, "1/m: a new edge's inverse depth before its first observation (mono)"},
      {"mono", "initial_sigma", &c.mono_initial_sigma, "1/m: and its sigma, fused with that observation"},
      {"mono", "track_sigma", &c.mono_track_sigma, "1/m: only edges whose inverse-depth sigma is below this carry the pose (0: the odometry is the motion)"},
      {"mono", "effective_edges", &c.mono_effective_edges, "tracker.effective_edges in mono: the odometry carries the translation, the edges correct the rotation"},
      {"mono", "translation_sigma", &c.mono_translation_sigma, "m: odometry's translation noise in mono, every direction (its only scale)"},
      {"mono", "temporal_frames", &c.mono_temporal_frames, "the temporal search looks this many frames back (stereo: mapping.temporal_frames)"},
      {"mono", "temporal_long_frames", &c.mono_temporal_long_frames, "mapping.temporal_long_frames in mono"},
      {"mono", "temporal_max_listed", &c.mono_temporal_max_listed, "mapping.temporal_max_listed in mono"},
      {"mono", "depth_sigma_th", &c.mono_depth_sigma_th, "m: labels.depth_sigma_th in mono (one camera's depths err more)"},
      {"mono", "t_th", &c.mono_t_th, "labels.t_th in mono (its depths build up over frames)"},
      {"mono", "alarm_edges", &c.mono_alarm_edges, "labels.alarm_edges in mono (fewer of its edges are labelled)"},
      {"labels", "depth_sigma_th", &c.labels.depth_sigma_th, "m: an obstacle edge's depth sigma (sigma_rho / rho^2) is below this"},
      {"labels", "t_th", &c.labels.t_th, "an obstacle edge was matched in more frames than this"},
      {"labels", "cnt_l", &c.labels.cnt_l, "filter small components only from this many obstacle edges"},
      {"labels", "cnt_h", &c.labels.cnt_h, "... up to this many"},
      {"labels", "n_t", &c.labels.n_t, "px: neighbourhood (L1) of the component filter, its cell size"},
      {"labels", "min_component", &c.labels.min_component, "obstacle edges a component needs to stay"},
      {"labels", "alarm_edges", &c.labels.alarm_edges, "vision alarm at this many obstacle edges (before growth) at 640x480, scaled with the square root of the image area"},
      {"labels", "grow_sigma_factor", &c.labels.grow_sigma_factor, "growth: an edge in S one frame short of t_th or this many times less certain joins the labels (0: off) ..."},
      {"labels", "grow_cells", &c.labels.grow_cells, "... when labels within this many cells (n_t px) either way ..."},
      {"labels", "grow_agree_sigmas", &c.labels.grow_agree_sigmas, "... lie at its depth: their mean within this many of its depth sigmas"},
      {"labels", "min_step_m", &c.count_min_step_m, "m: a frame counts toward t only when the camera moved this far since the last (standing still, views repeat their errors)"},
      {"labels", "ray_margin_sigmas", &c.labels.ray_margin_sigmas, "an obstacle edge's ray is inside S's sides over this many depth sigmas either way (0: its point alone)"},
      {"volume", "x_min", &c.volume.x_min, "m, left camera frame (x right): the obstacle volume S"},
      {"volume", "x_max", &c.volume.x_max, "m"},
      {"volume", "y_min", &c.volume.y_min, "m (y down): top of S"},
      {"volume", "y_max", &c.volume.y_max, "m: bottom of S, a few cm above the floor"},
      {"volume", "z_min", &c.volume.z_min, "m (z forward): nearest"},
      {"volume", "z_max", &c.volume.z_max, "m: farthest"},
  };
}

int line_of(const YAML::Node& n) { return n.Mark().line + 1; }

}  // namespace

bool load_config(const std::filesystem::path& file, DetectorConfig& config) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw InputError::at(file, 0, "cannot read configuration");
  } catch (const YAML::Exception& e) {
    throw InputError::at(file, e.mark.line + 1, e.msg);
  }
  if (root.IsNull()) return false;
  if (!root.IsMap()) throw InputError::at(file, line_of(root), "expected sections of keys");
  auto table = entries(config);
  bool volume = false;
  for (const auto& section : root) {
    const std::string name = section.first.as<std::string>();
    if (name == "mode" || name == "backend" || name == "device") {
      const std::string v = section.second.IsNull() ? "" : section.second.as<std::string>();
      if (name == "mode") {
        if (v != "stereo" && v != "mono") throw InputError::at(file, line_of(section.second), "mode: stereo or mono");
        config.mode = v == "mono" ? Mode::mono : Mode::stereo;
      } else if (name == "backend") {
        if (std::find(std::begin(kBackendNames), std::end(kBackendNames), v) == std::end(kBackendNames))
          throw InputError::at(file, line_of(section.second), "backend: simd, ref or opencl");
        config.backend = v;
      } else {
        config.opencl_device = v;
      }
      continue;
    }
    const bool known = std::any_of(table.begin(), table.end(), [&](const Entry& e) { return name == e.section; });
    if (!known || !section.second.IsMap())
      throw InputError::at(file, line_of(section.first), "'" + name + "' is not a section of the configuration");
    for (const auto& kv : section.second) {
      const std::string key = kv.first.as<std::string>();
      auto it = std::find_if(table.begin(), table.end(), [&](const Entry& e) { return name == e.section && key == e.key; });
      if (it == table.end()) throw InputError::at(file, line_of(kv.first), "unknown parameter " + name + "." + key);
      try {
        if (auto* d = std::get_if<double*>(&it->value)) **d = kv.second.as<double>();
        else **std::get_if<int*>(&it->value) = kv.second.as<int>();
      } catch (const YAML::Exception&) {
        throw InputError::at(file, line_of(kv.second), name + "." + key + ": expected a number");
      }
      volume = volume || name == "volume";
    }
  }
  const Volume& v = config.volume;
  if (volume && !(v.x_min < v.x_max && v.y_min < v.y_max && v.z_min < v.z_max))
    throw InputError::at(file, 0, "volume needs x_min < x_max, y_min < y_max and z_min < z_max");
  const ThresholdControl& t = config.threshold;
  if (!(0 < t.min_gain && t.min_gain <= t.gain)) throw InputError::at(file, 0, "threshold needs 0 < min_gain <= gain");
  if (config.track_min_frames < 0) throw InputError::at(file, 0, "mapping needs track_min_frames >= 0");
  const TrackerParams& k = config.tracker;
  if (!(k.gyro_rotation_sigma > 0 && k.gyro_bias_sigma >= 0 && k.gyro_bias_walk >= 0 &&
        (k.learn_gyro_bias == 0 || k.learn_gyro_bias == 1)))
    throw InputError::at(file, 0,
                         "tracker needs gyro_rotation_sigma > 0, gyro_bias_sigma >= 0, gyro_bias_walk >= 0 and learn_gyro_bias 0 or 1");
  if (!(k.gravity_tilt_sigma >= 0 && k.accel_tilt_sigma >= 0 && k.edge_pull_sigma >= 0 && k.edge_pull_time >= 0))
    throw InputError::at(file, 0,
                         "tracker needs gravity_tilt_sigma, accel_tilt_sigma, edge_pull_sigma and edge_pull_time >= 0");
  return volume;
}

std::string config_yaml(const DetectorConfig& config) {
  DetectorConfig c = config;
  std::ostringstream out;
  out << "# thinobs detector configuration: every parameter with its value.\n"
         "# Pass a file with any subset of it to `thinobs run --config FILE`.\n"
         "mode: " << (c.mode == Mode::mono ? "mono" : "stereo") << "\nbackend: " << c.backend
      << "             # simd, ref or opencl\ndevice: \"" << c.opencl_device
      << "\"               # opencl: P:D or part of a name (`thinobs devices`); empty: $THINOBS_OPENCL_DEVICE, else the first GPU\n";
  std::string section;
  for (const Entry& e : entries(c)) {
    if (section != e.section) {
      section = e.section;
      out << "\n" << section << ":" << (section == "volume" ? "  # only when set here; else the sequence's gt/volume.yaml" : "")
          << "\n";
    }
    std::ostringstream v;
    if (auto* d = std::get_if<double*>(&e.value)) v << **d;
    else v << **std::get_if<int*>(&e.value);
    out << "  " << e.key << ": " << v.str() << std::string(std::max<std::size_t>(1, 14 - v.str().size()), ' ') << "# "
        << e.meaning << "\n";
  }
  return out.str();
}

}  // namespace thinobs
