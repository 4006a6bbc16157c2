#include "host/pipeline/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <functional>
#include <iterator>
#include <sstream>
#include <variant>

#include "host/report.hpp"

namespace thinobs {

namespace {

// What a parameter may hold: a finite number in [lo, hi] (lo itself excluded
// where lo_open), an integer where its field is one.
struct Domain {
  double lo, hi;
  bool lo_open;
  bool holds(double v) const { return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi; }
  std::string text() const {
    std::ostringstream s;
    if (hi == kInfinity) s << (lo == -kInfinity ? "finite" : (lo_open ? "> " : ">= ") + number_text(lo));
    else s << "in " << (lo_open ? "(" : "[") << number_text(lo) << ", " << number_text(hi) << "]";
    return s.str();
  }
  static std::string number_text(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
};
constexpr Domain any{-Domain::kInfinity, Domain::kInfinity, false};
constexpr Domain positive{0, Domain::kInfinity, true};
constexpr Domain non_negative{0, Domain::kInfinity, false};
constexpr Domain flag{0, 1, false};
constexpr Domain in(double lo, double hi) { return {lo, hi, false}; }
constexpr Domain above(double lo, double hi) { return {lo, hi, true}; }
constexpr Domain at_least(double lo) { return {lo, Domain::kInfinity, false}; }

struct Entry {
  const char* section;
  const char* key;
  std::variant<double*, int*> value;
  Domain domain;
  const char* meaning;
  std::string name() const { return std::string(section) + "." + key; }
  double number() const {
    if (auto* d = std::get_if<double*>(&value)) return **d;
    return **std::get_if<int*>(&value);
  }
};

// Pairs of parameters that must keep an order: first < second (or <= where not strict).
struct Order {
  const char* first;
  const char* second;
  bool strict;
};
const Order kOrders[] = {
    {"edges.low_threshold", "edges.high_threshold", false},
    {"threshold.min_high", "threshold.max_high", false},
    {"threshold.min_gain", "threshold.gain", false},
    {"mapping.min_rho", "mapping.max_rho", true},
    {"mapping.temporal_frames", "mapping.temporal_long_frames", false},
    {"mono.temporal_frames", "mono.temporal_long_frames", false},
    {"labels.cnt_l", "labels.cnt_h", false},
    {"rig.min_baseline_m", "rig.max_baseline_m", true},
    {"vision.dark_level", "vision.bright_level", true},
    {"mapping.stereo_min_depth_m", "volume.z_max", false},  // a stereo search from beyond S's far end sees none of S
    {"volume.x_min", "volume.x_max", true},
    {"volume.y_min", "volume.y_max", true},
    {"volume.z_min", "volume.z_max", true},
};

std::vector<Entry> entries(DetectorConfig& c) {
  return {
      {"edges", "sigma0", &c.edges.sigma0, in(0.5, 5), "px, the finer Gaussian of the DoG"},
      {"edges", "sigma_ratio", &c.edges.sigma_ratio, above(1, 3), "the coarser Gaussian's sigma over sigma0"},
      {"edges", "high_threshold", &c.edges.high_threshold, positive, "grey levels/px: strong edge (start value when controlled)"},
      {"edges", "low_threshold", &c.edges.low_threshold, positive, "grey levels/px: weak edge, kept when linked to a strong one"},
      {"edges", "line_boost", &c.edges.line_boost, flag, "1: a thin structure's flanks (an opposite crossing close by) count 3 times as strong; 0: off"},
      {"edges", "noise_floor_sigmas", &c.edges.noise_floor_sigmas, non_negative, "... only a crossing this many sigmas of the frame's gradient noise above zero (0: any)"},
      {"threshold", "target_edges", &c.threshold.target_edges, non_negative, "edges per 640x480 frame the thresholds follow (0: fixed)"},
      {"threshold", "low_over_high", &c.threshold.low_over_high, above(0, 1), "the weak threshold as a share of the strong one"},
      {"threshold", "min_high", &c.threshold.min_high, positive, "lowest strong threshold the controller may set"},
      {"threshold", "max_high", &c.threshold.max_high, positive, "highest strong threshold the controller may set"},
      {"threshold", "gain", &c.threshold.gain, above(0, 2), "exponent of the correction (count / target)^gain, at most"},
      {"threshold", "min_gain", &c.threshold.min_gain, positive, "the smallest it halves to when the count crosses the target"},
      {"search", "max_angle_deg", &c.search.max_angle_deg, above(0, 90), "gradient directions of a match agree within this"},
      {"search", "max_magnitude_ratio", &c.search.max_magnitude_ratio, at_least(1), "gradient magnitudes of a match within this factor"},
      {"tracker", "search_radius_px", &c.tracker.search_radius_px, above(0, 64), "a warped edge matches the nearest new edge within this; edges landing within it of the border are not counted"},
      {"tracker", "huber_px", &c.tracker.huber_px, positive, "robust weight: quadratic within, linear beyond"},
      {"tracker", "max_angle_deg", &c.tracker.max_angle_deg, above(0, 90), "gradient directions of a tracking match agree within this"},
      {"tracker", "prior_rotation_sigma", &c.tracker.prior_rotation_sigma, positive, "rad: noise of odometry's rotation, no gyro (lambda_w = 1/sigma^2)"},
      {"tracker", "gyro_rotation_sigma", &c.tracker.gyro_rotation_sigma, positive, "rad: noise of a gyro's rotation over a frame, its bias taken out"},
      {"tracker", "learn_gyro_bias", &c.tracker.learn_gyro_bias, flag, "1: learn the gyro's bias from tracking and take it out; 0: the gyro as it is"},
      {"tracker", "gyro_bias_sigma", &c.tracker.gyro_bias_sigma, non_negative, "rad/s: the gyro's bias expected before any frame is tracked"},
      {"tracker", "gyro_bias_walk", &c.tracker.gyro_bias_walk, non_negative, "rad/s per sqrt(s): how fast the gyro's bias wanders"},
      {"tracker", "gravity_tilt_sigma", &c.tracker.gravity_tilt_sigma, non_negative, "rad: noise of the accelerometer's up a frame, the wheels' acceleration out (0: gravity not used)"},
      {"tracker", "accel_tilt_sigma", &c.tracker.accel_tilt_sigma, non_negative, "rad: the accelerometer's own tilt expected (its bias over g)"},
      {"tracker", "edge_pull_sigma", &c.tracker.edge_pull_sigma, non_negative, "rad/s: a pull of the edges on pitch and roll that lasts, told from the bias by gravity"},
      {"tracker", "edge_pull_time", &c.tracker.edge_pull_time, non_negative, "s: how long such a pull lasts"},
      {"tracker", "prior_translation_sigma", &c.tracker.prior_translation_sigma, positive, "m: noise of odometry's translation across its step (lambda_v)"},
      {"tracker", "prior_along_track_sigma", &c.tracker.prior_along_track_sigma, positive, "m: and along its step (wheel radius, slip: the edges measure it)"},
      {"tracker", "depth_noise_correction", &c.tracker.depth_noise_correction, flag, "1: the depths' noise taken out of the tracked translation (no shortening); 0: not"},
      {"tracker", "guess_rotation_sigma", &c.tracker.guess_rotation_sigma, positive, "rad: noise of a constant-velocity rotation (no odometry, no gyro)"},
      {"tracker", "guess_translation_sigma", &c.tracker.guess_translation_sigma, positive, "m: noise of a constant-velocity translation (no odometry)"},
      {"tracker", "effective_edges", &c.tracker.effective_edges, non_negative, "the edge term counts as at most this many independent matches (0: all)"},
      {"tracker", "max_iterations", &c.tracker.max_iterations, in(1, 1000), "Levenberg-Marquardt iterations at most"},
      {"tracker", "max_edges", &c.tracker.max_edges, non_negative, "track with at most this many edges, every k-th of those certain enough (0: all)"},
      {"tracker", "min_matches", &c.tracker.min_matches, at_least(1), "fewer matched edges: tracking is lost, the map restarts"},
      {"tracker", "min_match_share", &c.tracker.min_match_share, in(0, 1), "or fewer than this share of the tracked edges"},
      {"rig", "min_baseline_m", &c.min_baseline_m, positive, "m: a stereo rig's baseline must be at least this (a calibration in millimetres stops the run)"},
      {"rig", "max_baseline_m", &c.max_baseline_m, positive, "m: and at most this"},
      {"tracker", "prior_disagreement", &c.tracker.prior_disagreement, positive, "a tracked step farther from the odometry's than this share of its length (+ 3 prior_translation_sigma) is flagged unreliable"},
      {"stream", "late_window_s", &c.stream.late_window_s, non_negative, "s: a sample this much older than its stream's newest is put in its place; older ones are dropped"},
      {"stream", "history_s", &c.stream.history_s, positive, "s: samples kept behind the newest"},
      {"stream", "imu_max_gap_s", &c.stream.imu_max_gap_s, positive, "s: a wider gap between IMU samples is reported and no gyro prior spans it"},
      {"stream", "odometry_max_gap_s", &c.stream.odometry_max_gap_s, positive, "s: the same for odometry"},
      {"vision", "dark_level", &c.vision.dark_level, in(0, 255), "grey level: a pixel at or below is black"},
      {"vision", "bright_level", &c.vision.bright_level, in(0, 255), "grey level: a pixel at or above is white"},
      {"vision", "clipped_share", &c.vision.clipped_share, above(0, 1), "a frame with this share of black (white) pixels is flagged dark (saturated)"},
      {"vision", "frozen_mean_diff", &c.vision.frozen_mean_diff, non_negative, "grey levels: an image this close to the last, while the odometry moved, is frozen (not used)"},
      {"vision", "min_edges", &c.vision.min_edges, non_negative, "per 640x480 frame (scaled with the area): fewer edges are flagged few_edges"},
      {"mapping", "stereo_min_depth_m", &c.stereo_min_depth_m, non_negative, "m: nearest depth the stereo search looks at: a new edge searches disparities up to B f / this (0: the volume's z_min)"},
      {"mapping", "stereo_sigma_px", &c.stereo_sigma_px, positive, "px: disparity noise of one clean stereo match"},
      {"mapping", "stereo_row_band", &c.stereo_row_band, in(0, 8), "a steep edge's (normal within 45 degrees of the row) stereo candidates include the edges of this many rows above and below"},
      {"mapping", "stereo_max_listed", &c.stereo_max_listed, in(1, 1024), "stereo candidates compared by grey levels, at most (more: their spread stands)"},
      {"stereo_match", "window_radius", &c.stereo_match.window_radius, in(1, 15), "px: the views are compared over (2r + 1)^2 pixels (ZNCC)"},
      {"stereo_match", "equal_merit_factor", &c.stereo_match.equal_merit_factor, at_least(1), "candidates whose 1 - ZNCC is within this factor of the best's ..."},
      {"stereo_match", "equal_merit_floor", &c.stereo_match.equal_merit_floor, non_negative, "... plus this are of equal merit: their spread is the variance"},
      {"stereo_match", "min_correlation", &c.stereo_match.min_correlation, in(-1, 1), "a best candidate's ZNCC below this is no match"},
      {"stereo_match", "same_place_px", &c.stereo_match.same_place_px, positive, "px: equal-merit candidates closer than this are one place; several places: no measurement"},
      {"stereo_match", "compare_propagated", &c.stereo_match.compare_propagated, flag, "1: a propagated edge's candidates are compared by grey levels too; 0: only a new edge's"},
      {"mapping", "temporal_sigma_px", &c.temporal_sigma_px, positive, "px: position noise of one clean temporal match"},
      {"mapping", "propagate_match_px", &c.propagate_match_px, above(0, 64), "px: a propagated edge takes the new edge within this"},
      {"mapping", "process_sigma", &c.process_sigma, non_negative, "1/m per frame: inverse-depth noise the motion model leaves out"},
      {"mapping", "min_rho", &c.min_rho, positive, "1/m: farthest depth a new edge is searched at (1/min_rho m)"},
      {"mapping", "max_rho", &c.max_rho, positive, "1/m: nearest depth a new edge is searched at"},
      {"mapping", "min_parallax_px", &c.min_parallax_px, non_negative, "px: a shorter epipolar segment gives no observation"},
      {"mapping", "min_aperture_cos", &c.min_aperture_cos, above(0, 1), "a temporal match's variance grows as 1/cos^2 (edge normal to search line), cos >= this"},
      {"mapping", "stereo_min_aperture_cos", &c.stereo_min_aperture_cos, above(0, 1), "the same for a stereo match (the search line is the row)"},
      {"mapping", "temporal_frames", &c.temporal_frames, in(1, 64), "stereo: the temporal search looks this many frames back"},
      {"mapping", "temporal_long_frames", &c.temporal_long_frames, in(1, 64), "stereo: and twice, four times as far, up to this many frames, for edges that need it"},
      {"mapping", "temporal_max_listed", &c.temporal_max_listed, in(0, 1024), "stereo: temporal candidates listed, at most; at several places or more than listed: no measurement (0: their mean)"},
      {"mapping", "temporal_min_flow", &c.temporal_min_flow, non_negative, "px per 1/m: an edge moving less across itself at a baseline takes the next longer one"},
      {"mapping", "track_sigma_px", &c.track_sigma_px, positive, "px: only edges whose disparity sigma is below this carry the pose"},
      {"mapping", "track_min_frames", &c.track_min_frames, non_negative, "stereo: edges matched in this many frames carry the pose first; the rest fill the tracker's budget"},
      {"mapping", "output_sigma_px", &c.output_sigma_px, positive, "px: edges whose disparity sigma is above this are not written out"},
      {"mono", "initial_rho", &c.mono.initial_rho, positive, "1/m: a new edge's inverse depth before its first observation (mono)"},
      {"mono", "initial_sigma", &c.mono.initial_sigma, positive, "1/m: and its sigma, fused with that observation"},
      {"mono", "track_sigma", &c.mono.track_sigma, non_negative, "1/m: only edges whose inverse-depth sigma is below this carry the pose (0: the odometry is the motion)"},
      {"mono", "effective_edges", &c.mono.effective_edges, non_negative, "tracker.effective_edges in mono: the odometry carries the translation, the edges correct the rotation"},
      {"mono", "translation_sigma", &c.mono.translation_sigma, positive, "m: odometry's translation noise in mono, every direction (its only scale)"},
      {"mono", "temporal_frames", &c.mono.temporal_frames, in(1, 64), "the temporal search looks this many frames back (stereo: mapping.temporal_frames)"},
      {"mono", "temporal_long_frames", &c.mono.temporal_long_frames, in(1, 64), "mapping.temporal_long_frames in mono"},
      {"mono", "temporal_max_listed", &c.mono.temporal_max_listed, in(0, 1024), "mapping.temporal_max_listed in mono"},
      {"mono", "depth_sigma_th", &c.mono.depth_sigma_th, positive, "m: labels.depth_sigma_th in mono (one camera's depths err more)"},
      {"mono", "t_th", &c.mono.t_th, non_negative, "labels.t_th in mono (its depths build up over frames)"},
      {"mono", "alarm_edges", &c.mono.alarm_edges, at_least(1), "labels.alarm_edges in mono (fewer of its edges are labelled)"},
      {"labels", "depth_sigma_th", &c.labels.depth_sigma_th, positive, "m: an obstacle edge's depth sigma (sigma_rho / rho^2) is below this"},
      {"labels", "t_th", &c.labels.t_th, non_negative, "an obstacle edge was matched in more frames than this"},
      {"labels", "cnt_l", &c.labels.cnt_l, non_negative, "filter small components only from this many obstacle edges"},
      {"labels", "cnt_h", &c.labels.cnt_h, non_negative, "... up to this many"},
      {"labels", "n_t", &c.labels.n_t, in(1, 64), "px: neighbourhood (L1) of the component filter, its cell size"},
      {"labels", "min_component", &c.labels.min_component, non_negative, "obstacle edges a component needs to stay"},
      {"labels", "alarm_edges", &c.labels.alarm_edges, at_least(1), "vision alarm at this many obstacle edges (before growth) at 640x480, scaled with the square root of the image area"},
      {"labels", "grow_sigma_factor", &c.labels.grow_sigma_factor, non_negative, "growth: an edge in S one frame short of t_th or this many times less certain joins the labels (0: off) ..."},
      {"labels", "grow_cells", &c.labels.grow_cells, in(0, 64), "... when labels within this many cells (n_t px) either way ..."},
      {"labels", "grow_agree_sigmas", &c.labels.grow_agree_sigmas, non_negative, "... lie at its depth: their mean within this many of its depth sigmas"},
      {"labels", "min_step_m", &c.count_min_step_m, non_negative, "m: a frame counts toward t only when the camera moved this far since the last (standing still, views repeat their errors)"},
      {"labels", "ray_margin_sigmas", &c.labels.ray_margin_sigmas, non_negative, "an obstacle edge's ray is inside S's sides over this many depth sigmas either way (0: its point alone)"},
      {"volume", "x_min", &c.volume.x_min, any, "m, left camera frame (x right): the obstacle volume S"},
      {"volume", "x_max", &c.volume.x_max, any, "m"},
      {"volume", "y_min", &c.volume.y_min, any, "m (y down): top of S"},
      {"volume", "y_max", &c.volume.y_max, any, "m: bottom of S, a few cm above the floor"},
      {"volume", "z_min", &c.volume.z_min, non_negative, "m (z forward): nearest"},
      {"volume", "z_max", &c.volume.z_max, positive, "m: farthest"},
  };
}

int line_of(const YAML::Node& n) { return n.Mark().line + 1; }

bool read_sections(const YAML::Node& root, const std::filesystem::path& file, DetectorConfig& config) {
  auto table = entries(config);
  bool volume = false;
  std::map<std::string, int> line;  // of each key the file sets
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
      double v = 0;
      try {
        v = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        throw InputError::at(file, line_of(kv.second), it->name() + ": expected a number");
      }
      if (auto* d = std::get_if<double*>(&it->value)) {
        **d = v;
      } else {
        if (!(std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e9))
          throw InputError::at(file, line_of(kv.second), it->name() + ": expected an integer");
        **std::get_if<int*>(&it->value) = static_cast<int>(v);
      }
      if (!it->domain.holds(v))
        throw InputError::at(file, line_of(kv.second), it->name() + ": " + kv.second.Scalar() + " is not " + it->domain.text());
      line[it->name()] = line_of(kv.second);
      volume = volume || name == "volume";
    }
  }
  if (const auto problem = config_problem(config))
    throw InputError::at(file, std::max(line[problem->key], line[problem->other]), problem->what);
  return volume;
}


}  // namespace

std::optional<ConfigProblem> config_problem(const DetectorConfig& config) {
  DetectorConfig c = config;
  const auto table = entries(c);
  for (const Entry& e : table)
    if (!e.domain.holds(e.number()))
      return ConfigProblem{e.name(), "", e.name() + ": " + Domain::number_text(e.number()) + " is not " + e.domain.text()};
  const auto value = [&](const std::string& name) {
    return std::find_if(table.begin(), table.end(), [&](const Entry& e) { return e.name() == name; })->number();
  };
  for (const Order& o : kOrders) {
    const double a = value(o.first), b = value(o.second);
    if (o.strict ? !(a < b) : !(a <= b))
      return ConfigProblem{o.first, o.second,
                           std::string(o.first) + " (" + Domain::number_text(a) + ") must be " + (o.strict ? "<" : "<=") +
                               " " + o.second + " (" + Domain::number_text(b) + ")"};
  }
  return std::nullopt;
}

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
  try {
    return read_sections(root, file, config);
  } catch (const YAML::Exception& e) {  // a list where a key was expected, a map where a word was
    throw InputError::at(file, e.mark.line + 1, "unexpected YAML structure (" + e.msg + ")");
  }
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
        << e.meaning << " (" << e.domain.text() << ")\n";
  }
  return out.str();
}

}  // namespace thinobs
