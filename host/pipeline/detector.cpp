#include "host/pipeline/detector.hpp"
#include "host/estimation/image_noise.hpp"
#include "host/pipeline/config.hpp"
#include "stages/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace thinobs {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A host step's time since t0, also a span of a timeline being recorded.
double step_ms(const char* step, std::chrono::steady_clock::time_point t0) {
  const auto now = std::chrono::steady_clock::now();
  timeline::record("host", step, t0, now);
  return std::chrono::duration<double, std::milli>(now - t0).count();
}

// An edge only fixes its position across itself: along a search line at an
// angle to its normal, a position error sigma becomes sigma / |cos(angle)|.
double aperture_factor(float gx, float gy, double dir_x, double dir_y, double min_cos) {
  const double n = std::hypot(gx, gy);
  const double c = std::max(n > 0 ? std::abs(gx * dir_x + gy * dir_y) / n : 0.0, min_cos);
  return 1.0 / (c * c);
}

// Keeps `count` of the edges, every k-th: spread over the image as the list is.
void keep_spread(std::vector<TrackedEdge>& edges, int count) {
  if (static_cast<int>(edges.size()) <= count) return;
  const double stride = static_cast<double>(edges.size()) / count;
  for (int k = 0; k < count; ++k) edges[k] = edges[static_cast<std::size_t>(k * stride)];
  edges.resize(count);
}

// Whether a prior says the camera moved: odometry's translation, or a gyro's turn.
bool moved(const MotionPrior& p) {
  constexpr double kMinStepM = 0.002, kMinTurnRad = 0.002;
  if (p.source == MotionPrior::Source::odometry && p.T_new_current.translation().norm() >= kMinStepM) return true;
  return p.gyro && Eigen::AngleAxisd(p.T_new_current.linear()).angle() >= kMinTurnRad;
}

// A tracked step the odometry contradicts: farther from its translation than
// a share of its length, beyond its noise.
bool disagrees_with_odometry(const Eigen::Isometry3d& tracked, const MotionPrior& prior, const TrackerParams& p) {
  if (prior.source != MotionPrior::Source::odometry) return false;
  const Eigen::Vector3d t = prior.T_new_current.translation();
  return (tracked.translation() - t).norm() > p.prior_disagreement * t.norm() + 3 * p.prior_translation_sigma;
}

// Before any member is built from it: a NaN blur or a zero cell size would fail inside them.
const DetectorConfig& validated(const DetectorConfig& config) {
  if (const auto problem = config_problem(config)) throw std::invalid_argument("configuration: " + problem->what);
  return config;
}

}  // namespace

std::optional<std::string> rig_problem(const DetectorConfig& config, const RectifiedGeometry& geometry) {
  const double b = geometry.baseline;
  if (!(b > 0)) return "stereo mode needs a stereo pair (the geometry has no baseline)";
  if (b < config.min_baseline_m || b > config.max_baseline_m) {
    std::ostringstream s;
    s << "the stereo baseline is " << b << " m, outside rig.min_baseline_m .. rig.max_baseline_m (" << config.min_baseline_m
      << " .. " << config.max_baseline_m << " m): a calibration in millimetres? (a rig really so wide or narrow sets them)";
    return s.str();
  }
  return std::nullopt;
}

Detector::ModeParams Detector::mode_params(const DetectorConfig& c, const RectifiedGeometry& g) {
  ModeParams m;
  m.tracker = c.tracker;
  m.labels = c.labels;
  const bool mono = c.mode == Mode::mono;
  if (mono) {
    m.tracker.effective_edges = c.mono.effective_edges;
    m.tracker.prior_translation_sigma = m.tracker.prior_along_track_sigma = c.mono.translation_sigma;
    m.labels.depth_sigma_th = c.mono.depth_sigma_th, m.labels.t_th = c.mono.t_th;
    m.new_edge_prior = InverseDepth{c.mono.initial_rho, c.mono.initial_sigma * c.mono.initial_sigma};
  }
  m.track_max_sigma = mono ? c.mono.track_sigma : c.track_sigma_px / g.disparity_scale();
  m.track_min_frames = mono ? 0 : c.track_min_frames;
  m.untracked_sigma = mono ? c.mono.translation_sigma : c.tracker.prior_along_track_sigma;
  m.temporal_frames = mono ? c.mono.temporal_frames : c.temporal_frames;
  m.temporal_long_frames = mono ? c.mono.temporal_long_frames : c.temporal_long_frames;
  m.temporal_max_listed = std::max(0, mono ? c.mono.temporal_max_listed : c.temporal_max_listed);
  m.alarm_edges = static_cast<int>(std::lround((mono ? c.mono.alarm_edges : c.labels.alarm_edges) *
                                               std::sqrt(double(g.width) * g.height / (640.0 * 480.0))));
  return m;
}

Detector::Detector(const DetectorConfig& config, const RectifiedGeometry& geometry,
                   const std::optional<SonarRing>& sonar_ring, const Reporter& report)
    : config_(validated(config)),
      geometry_(geometry),
      backend_(make_backend(config.backend, config.opencl_device, report)),
      glue_threads_(backend_->runs_own_cpu_threads() ? LoopThreads::opencv : LoopThreads::openmp),
      pixels_on_device_(backend_->keep_pixels_on_device(true)),
      threshold_(config.edges,
                 [&] {
                   ThresholdControl c = config.threshold;
                   c.target_edges = static_cast<int>(
                       std::lround(c.target_edges * (double(geometry.width) * geometry.height / (640.0 * 480.0))));
                   return c;
                 }()),
      gradient_noise_per_grey_(gradient_noise_sigma(1.0, edge_plan(config.edges))),
      mode_(mode_params(config_, geometry)),
      gyro_bias_(config.tracker) {
  if (config_.mode == Mode::stereo)
    if (const auto problem = rig_problem(config_, geometry_)) throw std::invalid_argument(*problem);
  if (sonar_ring) sonar_.emplace(*sonar_ring, config_.volume, geometry_.T_B_C.inverse());
  min_edges_ = static_cast<int>(
      std::lround(config_.vision.min_edges * (double(geometry_.width) * geometry_.height / (640.0 * 480.0))));
}

void Detector::stereo_update(const cv::Mat1b& left_image, const cv::Mat1b& right_image, const EdgeMap& right,
                             std::vector<DetectedEdge>& edges, std::vector<InverseDepth>& state, FrameResult& r) {
  const double bf = geometry_.disparity_scale();
  const double max_disparity = this->max_disparity();
  requests_.resize(edges.size());
  const int n = static_cast<int>(edges.size());
  // Each edge its own: the results do not depend on the threads.
  for_each_range(glue_threads_, n, 0, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      SearchRequest& q = requests_[i];
      q.origin_x = edges[i].sx;
      q.origin_y = edges[i].sy;
      q.dir_x = -1;  // the right view sees a point at x - u
      q.dir_y = 0;
      q.gx = edges[i].gx;
      q.gy = edges[i].gy;
      double lo = 0, hi = max_disparity;
      if (state[i].rho > 0) {  // a propagated edge: its 2-sigma interval only (paper Section 3.2)
        const double u = state[i].rho * bf, su = std::sqrt(state[i].variance) * bf;
        lo = std::max(0.0, u - std::max(2 * su, 1.0));
        hi = std::min(max_disparity, u + std::max(2 * su, 1.0));
      }
      q.t_min = static_cast<float>(std::ceil(lo));
      q.t_max = static_cast<float>(hi);
    }
  });
  // Every candidate of the row listed, for the choice by the two views'
  // grey levels; a steep edge's also on the rows beside (stereo_row_band).
  // A shallow edge's neighbouring rows hold the same edge shifted along
  // them, placed on its own row by an extrapolation its slope makes long:
  // on a horizontal cable they made candidates at several places, and no
  // measurement.
  SearchParams params = config_.search;
  params.max_listed = config_.stereo_max_listed;
  const std::size_t K = static_cast<std::size_t>(params.max_listed);
  for (auto& part : stereo_parts_) part.edges.clear(), part.requests.clear();
  for (int i = 0; i < n; ++i) {
    const bool steep = edges[i].gx * edges[i].gx >= 0.5f * (edges[i].gx * edges[i].gx + edges[i].gy * edges[i].gy);
    StereoPart& part = stereo_parts_[steep ? 1 : 0];
    part.edges.push_back(i);
    part.requests.push_back(requests_[i]);
  }
  results_.resize(edges.size());
  candidates_of_.resize(edges.size());
  for (int k = 0; k < 2; ++k) {
    StereoPart& part = stereo_parts_[k];
    params.row_band = k == 1 ? config_.stereo_row_band : 0;
    backend_->search(right, part.requests, params, part.results, &part.listed);
    for (std::size_t j = 0; j < part.edges.size(); ++j) {
      results_[part.edges[j]] = part.results[j];
      candidates_of_[part.edges[j]] = part.listed.data() + j * K;
    }
  }
  const double quantisation = config_.stereo_sigma_px * config_.stereo_sigma_px;
  stereo_outcome_.resize(edges.size());
  // The choices cost unevenly: pieces of 256 edges, taken in turn.
  for_each_range(glue_threads_, n, 256, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      SearchResult s = results_[i];
      stereo_outcome_[i].is_new = !(state[i].rho > 0);
      StereoOutcome& outcome = stereo_outcome_[i].outcome;
      outcome = StereoOutcome::no_candidate;
      if (s.count == 0) continue;
      // Candidates at one place (one, or the same edge on the band's rows) need
      // no choice. Of more candidates than listed, the unlisted were not
      // compared: ambiguous, no measurement.
      if (s.count > 1) {
        if (static_cast<std::size_t>(s.count) > K) {
          outcome = StereoOutcome::over_listed;
          continue;
        }
        StereoChoice c = stereo_places(candidates_of_[i], s.count, config_.stereo_match);
        // At several places, a new edge's candidates (its whole row) are
        // compared by the views' grey levels, and so are a propagated edge's
        // (within its 2-sigma interval) unless compare_propagated is off.
        if (c.places > 1 && (config_.stereo_match.compare_propagated || stereo_outcome_[i].is_new))
          c = choose_stereo_match(left_image, right_image, edges[i].x, edges[i].y, candidates_of_[i], s.count,
                                  config_.stereo_match);
        // Nothing like the edge, or alike at several places: no measurement.
        if (c.count == 0 || c.places > 1) {
          outcome = c.count == 0 ? StereoOutcome::unlike : StereoOutcome::ambiguous;
          continue;
        }
        s.mean_t = static_cast<float>(c.mean), s.variance = static_cast<float>(c.variance);
      }
      // Ambiguous matches (several candidates) give a large variance: little weight.
      const double rho = s.mean_t / bf;
      const double var = (s.variance + quantisation) * aperture_factor(edges[i].gx, edges[i].gy, 1.0, 0.0, config_.stereo_min_aperture_cos) / (bf * bf);
      if (!(rho > 0)) continue;
      outcome = StereoOutcome::measured;
      state[i] = state[i].rho > 0 ? fuse(state[i], rho, var) : InverseDepth{rho, var};
    }
  });
  for (int i = 0; i < n; ++i) {
    StereoOutcomes& counts = stereo_outcome_[i].is_new ? r.stereo_new : r.stereo_propagated;
    switch (stereo_outcome_[i].outcome) {
      case StereoOutcome::no_candidate: ++counts.no_candidate; break;
      case StereoOutcome::over_listed: ++counts.over_listed; break;
      case StereoOutcome::unlike: ++counts.unlike; break;
      case StereoOutcome::ambiguous: ++counts.ambiguous; break;
      case StereoOutcome::measured: ++counts.measured; break;
    }
  }
}

double Detector::max_disparity() const {
  const double nearest = config_.stereo_min_depth_m > 0 ? config_.stereo_min_depth_m : config_.volume.z_min;
  return std::min(geometry_.disparity_scale() / nearest, static_cast<double>(geometry_.width));
}

Detector::Baseline Detector::baseline_to(PastFrame& earlier, const Eigen::Isometry3d& T_new_earlier,
                                         const Eigen::Matrix3d& translation_covariance,
                                         const Eigen::Matrix3d& rotation_covariance) const {
  // A new edge at inverse depth rho lies in the earlier frame at pi(a + rho b),
  // a = R' m, b = v' with (R', v') = earlier <- new: a segment of the epipolar line.
  Baseline out;
  out.earlier = &earlier;
  out.T = T_new_earlier.inverse();
  // The search takes the motion as exact; the length of its translation is
  // not. A temporal depth scales with it, and the tracker takes its steps
  // from those depths: left out, a step tracked short makes the depths near
  // and those depths the next steps short, frame after frame. So each
  // match's position counts that length's variance too. Only the length: the
  // translation's whole covariance, counted as independent from edge to
  // edge, blurred the near obstacles' depths.
  // b = v' = -R^T t, in the earlier frame's axes.
  out.length_covariance.setZero();
  if (out.T.translation().norm() > 1e-4) {
    const Eigen::Vector3d along = out.T.translation().normalized();
    const Eigen::Matrix3d b_covariance = out.T.linear() * translation_covariance * out.T.linear().transpose();
    out.length_covariance = along.dot(b_covariance * along) * along * along.transpose();
  }
  // The rotation's error moves every point alike, however near: over a long
  // baseline it adds up, as much as a horizontal cable's flow across itself.
  out.rotation_covariance = out.T.linear() * rotation_covariance * out.T.linear().transpose();
  return out;
}

void Detector::temporal_update(std::vector<Baseline>& baselines, std::vector<DetectedEdge>& edges,
                               std::vector<InverseDepth>& state) {
  temporal_requests(baselines, edges, state);
  // A search a baseline, of its edges' requests only.
  SearchParams params = config_.search;
  params.max_listed = mode_.temporal_max_listed;
  const std::size_t K = static_cast<std::size_t>(params.max_listed);
  const int n = static_cast<int>(edges.size());
  const int last = static_cast<int>(baselines.size()) - 1;
  baseline_listed_.resize(baselines.size());
  temporal_listed_.assign(edges.size(), nullptr);
  results_.resize(edges.size());
  for (int b = 0; b <= last; ++b) {
    std::vector<int>& which = baseline_edges_;
    which.clear();
    for (int i = 0; i < n; ++i)
      if (segments_[i].baseline == b) which.push_back(i);
    if (which.empty()) continue;
    baseline_requests_.resize(which.size());
    for (std::size_t k = 0; k < which.size(); ++k) baseline_requests_[k] = requests_[which[k]];
    backend_->search(earlier_map(*baselines[b].earlier), baseline_requests_, params, baseline_results_,
                     K ? &baseline_listed_[b] : nullptr);
    for (std::size_t k = 0; k < which.size(); ++k) {
      results_[which[k]] = baseline_results_[k];
      if (K) temporal_listed_[which[k]] = baseline_listed_[b].data() + k * K;
    }
  }
  temporal_fuse(baselines, K, edges, state);
}

// One request per edge, in edge order (an empty one, t_max < t_min, where
// there is nothing to search), each with the baseline it searches: each edge
// is its own, so the loops run over the cores with results that do not
// depend on their number.
void Detector::temporal_requests(const std::vector<Baseline>& baselines, const std::vector<DetectedEdge>& edges,
                                 const std::vector<InverseDepth>& state) {
  const RectifiedGeometry& g = geometry_;
  const auto project = [&](const Eigen::Vector3d& X) { return Eigen::Vector2d(g.fx * X.x() / X.z() + g.cx, g.fy * X.y() / X.z() + g.cy); };
  std::vector<Segment>& segments = segments_;
  segments.resize(edges.size());
  requests_.resize(edges.size());
  const int n = static_cast<int>(edges.size());
  const int last = static_cast<int>(baselines.size()) - 1;
  for_each_range(glue_threads_, n, 0, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      SearchRequest& q = requests_[i];
      q = SearchRequest{};
      q.t_max = -1;
      segments[i].baseline = -1;
      const Eigen::Vector3d m((edges[i].sx - g.cx) / g.fx, (edges[i].sy - g.cy) / g.fy, 1.0);
      const Eigen::Vector2d normal = Eigen::Vector2d(edges[i].gx, edges[i].gy).normalized();
      // The shortest baseline whose flow across the edge measures its depth
      // (temporal_min_flow px per 1/m), else the longest: forward motion moves
      // an edge near the focus of expansion, or one along its epipolar line (a
      // horizontal cable near the camera's height), little across itself.
      for (int b = 0; b <= last; ++b) {
        Segment s{baselines[b].T.linear() * m, baselines[b].T.translation(), config_.min_rho, config_.max_rho, {}, {}, b};
        if (state[i].rho > 0) {
          const double sd = std::sqrt(state[i].variance);
          s.rho_lo = std::max(config_.min_rho * 0.5, state[i].rho - 2 * sd);
          s.rho_hi = std::min(kMaxInverseDepth, state[i].rho + 2 * sd);
        }
        const Eigen::Vector3d X0 = s.a + s.rho_lo * s.b, X1 = s.a + s.rho_hi * s.b;
        if (X0.z() <= 1e-3 || X1.z() <= 1e-3) continue;
        const Eigen::Vector2d p0 = project(X0), p1 = project(X1);
        const double length = (p1 - p0).norm();
        if (length < config_.min_parallax_px) continue;  // no parallax: nothing to learn
        s.p0 = p0;
        s.dir = (p1 - p0) / length;
        const double flow = length * std::abs(s.dir.dot(normal)) / (s.rho_hi - s.rho_lo);
        if (flow < config_.temporal_min_flow && b < last) continue;
        q.origin_x = static_cast<float>(p0.x()), q.origin_y = static_cast<float>(p0.y());
        q.dir_x = static_cast<float>(s.dir.x()), q.dir_y = static_cast<float>(s.dir.y());
        q.t_min = 0, q.t_max = static_cast<float>(length);
        clip_to_image(q, g.width, g.height);  // a near depth's end of the line often lies far off the image
        q.gx = edges[i].gx, q.gy = edges[i].gy;
        segments[i] = s;
        break;
      }
    }
  });
}

void Detector::temporal_fuse(const std::vector<Baseline>& baselines, std::size_t K, const std::vector<DetectedEdge>& edges,
                             std::vector<InverseDepth>& state) {
  const RectifiedGeometry& g = geometry_;
  const std::vector<Segment>& segments = segments_;
  const int n = static_cast<int>(edges.size());
  const double quantisation = config_.temporal_sigma_px * config_.temporal_sigma_px;
  for_each_range(glue_threads_, n, 0, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const Segment& s = segments[i];
      if (s.baseline < 0) continue;
      const SearchResult& r = results_[i];
      if (r.count == 0) continue;
      // Candidates at several places (a repeated texture along the segment) or
      // more than listed: no measurement. Their mean lies between them.
      if (K && r.count > 1 &&
          (static_cast<std::size_t>(r.count) > K || stereo_places(temporal_listed_[i], r.count, config_.stereo_match).places > 1))
        continue;
      // Position along the segment -> inverse depth. With X = a + rho b,
      // t(rho) = (P + rho Q) / (a_z + rho b_z): a ratio of linear terms, solved in closed form.
      const double ox = g.cx - s.p0.x(), oy = g.cy - s.p0.y();
      const double P = (g.fx * s.a.x() + ox * s.a.z()) * s.dir.x() + (g.fy * s.a.y() + oy * s.a.z()) * s.dir.y();
      const double Q = (g.fx * s.b.x() + ox * s.b.z()) * s.dir.x() + (g.fy * s.b.y() + oy * s.b.z()) * s.dir.y();
      const double t = r.mean_t;
      if (!(std::abs(Q - t * s.b.z()) > 1e-12)) continue;
      const double rho = std::clamp((t * s.a.z() - P) / (Q - t * s.b.z()), s.rho_lo, s.rho_hi);
      const double depth_term = s.a.z() + rho * s.b.z();
      const double dt_drho = (Q * s.a.z() - P * s.b.z()) / (depth_term * depth_term);
      if (!(std::abs(dt_drho) > 1e-9)) continue;
      // The length's share moves the edge across itself: the aperture factor makes that a shift along the line.
      const Eigen::Vector2d normal = Eigen::Vector2d(edges[i].gx, edges[i].gy).normalized();
      const Baseline& base = baselines[s.baseline];
      const double length_px2 = landing_variance_px2(s.a + rho * s.b, rho, normal, base.length_covariance, g) +
                                rotation_landing_variance_px2(s.a + rho * s.b, normal, base.rotation_covariance, g);
      const double var = (r.variance + quantisation + length_px2) *
                         aperture_factor(edges[i].gx, edges[i].gy, s.dir.x(), s.dir.y(), config_.min_aperture_cos) /
                         (dt_drho * dt_drho);
      // A new edge: stereo has no prior to fuse with; mono starts from a vague guess.
      const InverseDepth prior = state[i].rho > 0 ? state[i] : mode_.new_edge_prior;
      state[i] = prior.rho > 0 ? fuse(prior, rho, var) : InverseDepth{rho, var};
    }
  });
}

const EdgeMap& Detector::earlier_map(PastFrame& past) {
  EdgeMap& map = earlier_edges_;
  if (earlier_number_ == past.number) return map;
  const int W = geometry_.width, H = geometry_.height;
  if (map.mask.rows != H || map.mask.cols != W) {
    map.mask.create(H, W), map.index.create(H, W);
    map.mask.setTo(0), map.index.setTo(-1);
    map.edges.clear();
  }
  // The list is copied into the map (a past frame is searched again at a
  // longer baseline); its pixels set again (unless they stay on the device),
  // the map equals the one the backend made, and so may keep its device copy's tag.
  const int old_n = pixels_on_device_ ? 0 : static_cast<int>(map.edges.size());
  for_each_range(glue_threads_, old_n, 0, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const EdgePixel& e = map.edges[i];
      map.mask(e.y, e.x) = 0, map.index(e.y, e.x) = -1;
    }
  });
  map.edges = past.edges;
  const int n = pixels_on_device_ ? 0 : static_cast<int>(map.edges.size());
  for_each_range(glue_threads_, n, 0, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const EdgePixel& e = map.edges[i];
      map.mask(e.y, e.x) = 255, map.index(e.y, e.x) = i;
    }
  });
  map.host_pixels = !pixels_on_device_;
  map.strong = past.strong;
  map.device_tag = past.device_tag;
  earlier_number_ = past.number;
  return map;
}

FrameResult Detector::process(const StereoInput& frame) {
  FrameResult r;
  process(frame, r);
  return r;
}

// Paper Fig. 1, a step a function.
void Detector::process(const StereoInput& frame, FrameResult& r) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<DetectedEdge> edges = std::move(r.edges);  // its buffer, handed back at the end
  r = FrameResult{};
  r.t = frame.t;
  if (frame.left.cols != geometry_.width || frame.left.rows != geometry_.height)
    throw std::invalid_argument("frame size differs from the geometry's");
  if (skip_frozen(frame, r)) {
    edges.clear();
    r.edges = std::move(edges);
    r.ms.total = ms_since(start);
    return;
  }
  r.blind = clipped_image(frame.left, config_.vision);

  // 1. Edges of both views (the right view's finished before the stereo
  // search: a device extracts them while the host tracks), and the distance
  // field of the left ones.
  extract_edges(frame, r);
  start_depths(edges);

  // 2. Tracking of the previous frame's edges, started at the prior.
  auto t0 = std::chrono::steady_clock::now();
  const Step step = track_step(frame, r);
  r.T_new_previous = step.T;
  r.ms.tracking = step_ms("tracking", t0);

  // 3. Propagation: each previous edge's depth moves to the new edge it lands on.
  t0 = std::chrono::steady_clock::now();
  if (step.propagate) propagate_depths(step.T, edges, state_);
  r.ms.mapping = step_ms("propagation", t0);

  // 4. Temporal: epipolar search into earlier frames, fused by EKF. Without
  // tracking, stereo restarts the map from the right view; mono has only
  // this search, with the (metric) prior as the motion.
  t0 = std::chrono::steady_clock::now();
  const Eigen::Isometry3d T_new_start = past_.empty() ? step.T : step.T * past_.back().T_frame_start;
  if (have_previous_ && (!r.tracking_lost || config_.mode == Mode::mono) && previous_t_ != frame.t) {
    make_baselines(step, T_new_start);
    temporal_update(baselines_, edges, state_);
  }
  r.ms.temporal = step_ms("temporal search", t0);

  // 5. Stereo: search the right view, fuse by EKF.
  if (config_.mode == Mode::stereo) stereo_step(frame, edges, r);
  finish_depths(edges);

  // 6. Labelling and alarms.
  t0 = std::chrono::steady_clock::now();
  label_and_alarm(frame, edges, r);
  r.ms.labelling = step_ms("labelling", t0);

  remember(frame, edges, T_new_start, step);
  r.edges = std::move(edges);
  r.ms.total = ms_since(start);
  timeline::record("frame", "frame", start, std::chrono::steady_clock::now());
}

void Detector::stereo_step(const StereoInput& frame, std::vector<DetectedEdge>& edges, FrameResult& r) {
  auto t0 = std::chrono::steady_clock::now();
  backend_->finish_edges(right_edges_);
  r.ms.edges += step_ms("right edges: finish", t0);
  t0 = std::chrono::steady_clock::now();
  stereo_update(frame.left, frame.right, right_edges_, edges, state_, r);
  r.ms.stereo = step_ms("stereo search", t0);
}

// A frozen camera repeats its last image while the robot moves: nothing in
// it is new, and matched as new it pulls the tracked motion toward standing
// still. It is not used; only the sonars watch. Without odometry or gyro it
// cannot be told from standing still.
bool Detector::skip_frozen(const StereoInput& frame, FrameResult& r) {
  if (!(have_previous_ && frame.prior && moved(*frame.prior) && same_image(frame.left, previous_left_, config_.vision)))
    return false;
  r.blind = Blindness::frozen;
  r.T_new_previous = frame.prior->T_new_current;
  r.sonar_alarm = sonar_alarm(frame);
  r.alarm = r.sonar_alarm;
  return true;
}

bool Detector::sonar_alarm(const StereoInput& frame) {
  if (!sonar_) return false;
  for (const SonarReading& s : frame.sonar) sonar_->add(s);
  return sonar_->alarm();
}

void Detector::extract_edges(const StereoInput& frame, FrameResult& r) {
  auto t0 = std::chrono::steady_clock::now();
  // The flank boost's floor from this frame's noise (both views alike: one kind of camera).
  const double gradient_noise = gradient_noise_per_grey_ * image_noise_sigma(frame.left, noise_histogram_);
  const auto plan_now = [&] {
    EdgeParams p = threshold_.params();
    p.boost_floor = p.noise_floor_sigmas * gradient_noise;
    return edge_plan(p);
  };
  EdgePlan plan = plan_now();
  backend_->edges(frame.left, plan, left_edges_);
  // The first frame has no earlier one to have set the thresholds: a few
  // passes over it bring the count near the target (the start value gave a
  // single Middlebury frame four times the target, mostly texture noise).
  for (int pass = 0; !have_previous_ && pass < 4; ++pass) {
    const int count = static_cast<int>(left_edges_.edges.size());
    if (threshold_.near_target(count)) break;
    threshold_.update(count);
    plan = plan_now();
    backend_->edges(frame.left, plan, left_edges_);
  }
  threshold_.update(static_cast<int>(left_edges_.edges.size()));
  if (r.blind == Blindness::none && static_cast<int>(left_edges_.edges.size()) < min_edges_) r.blind = Blindness::few_edges;
  r.ms.edges = step_ms("left edges", t0);
  t0 = std::chrono::steady_clock::now();
  // The field is read no farther than the tracker's search radius and the propagation's match distance.
  const DistanceParams reach{static_cast<int>(std::ceil(std::max(config_.tracker.search_radius_px, config_.propagate_match_px)))};
  backend_->distance(left_edges_, reach, field_);
  r.ms.distance = step_ms("distance", t0);
  if (config_.mode == Mode::stereo) {  // the left's thresholds
    t0 = std::chrono::steady_clock::now();
    backend_->start_edges(frame.right, plan, right_edges_);
    r.ms.edges += step_ms("right edges: start", t0);
  }
}

// The per-edge loops of the detector run over the cores too: 40,000 edges at
// 1280x720, a few megabytes to write a frame.
void Detector::start_depths(std::vector<DetectedEdge>& edges) {
  const int n = static_cast<int>(left_edges_.edges.size());
  edges.resize(left_edges_.edges.size());
  state_.resize(edges.size());
  for_each_range(glue_threads_, n, 0, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const EdgePixel& e = left_edges_.edges[i];
      edges[i] = DetectedEdge{};
      edges[i].x = e.x, edges[i].y = e.y, edges[i].sx = e.sx, edges[i].sy = e.sy, edges[i].gx = e.gx, edges[i].gy = e.gy;
      state_[i] = InverseDepth{0, 0};
    }
  });
}

void Detector::finish_depths(std::vector<DetectedEdge>& edges) const {
  const int n = static_cast<int>(edges.size());
  for_each_range(glue_threads_, n, 0, [&](int begin, int end) {
    for (int i = begin; i < end; ++i)
      if (state_[i].rho > 0) edges[i].rho = state_[i].rho, edges[i].sigma = std::sqrt(state_[i].variance);
  });
}

Detector::Step Detector::track_step(const StereoInput& frame, FrameResult& r) {
  Step step;
  // What is known of T's translation: the tracker's covariance, else the prior's loosest noise.
  step.translation_covariance = mode_.untracked_sigma * mode_.untracked_sigma * Eigen::Matrix3d::Identity();
  const double untracked_rotation_sigma = mode_.tracker.prior_rotation_sigma;
  step.rotation_covariance = untracked_rotation_sigma * untracked_rotation_sigma * Eigen::Matrix3d::Identity();
  if (!have_previous_) return step;
  const double dt = (frame.t - previous_t_) * 1e-9;
  // What the prior does not measure comes from the motion tracked last.
  const MotionPrior raw_prior = completed_prior(frame.prior, last_motion_, last_dt_, dt);
  MotionPrior prior = gyro_bias_.corrected(raw_prior, dt);  // the gyro's bias, as far as tracking has seen it, taken out
  select_tracked_edges();
  if (config_.mode == Mode::mono && static_cast<int>(tracked_.size()) < config_.tracker.min_matches) {
    // Mono without a map that could carry the pose (the start, or tracking
    // switched off by mono.track_sigma 0): the metric prior is the motion.
    step.T = prior.T_new_current;
    step.propagate = true;
    gyro_bias_.update(raw_prior, dt, nullptr);
  } else {
    const TrackResult tr = track(tracked_, left_edges_, field_, geometry_, prior, mode_.tracker, glue_threads_);
    r.tracking_lost = tr.lost;
    r.tracking_unreliable = !tr.lost && disagrees_with_odometry(tr.T_new_current, prior, config_.tracker);
    // Lost: stereo starts the map afresh rather than carry depths with a wrong
    // pose; mono, which could not, carries them with the prior.
    step.T = tr.lost ? prior.T_new_current : tr.T_new_current;
    if (!tr.lost)
      step.translation_covariance = tr.covariance.bottomRightCorner<3, 3>(),
      step.rotation_covariance = tr.covariance.topLeftCorner<3, 3>();
    step.propagate = !tr.lost || config_.mode == Mode::mono;
    gyro_bias_.update(raw_prior, dt, &tr);
  }
  last_motion_ = step.T;
  last_dt_ = dt;
  return step;
}

// Only edges whose depth is known carry the pose: a guessed depth biases the
// translation, and over a short step its uncertainty hardly shows in the
// image. Stereo: edges whose depth has been matched again in a later frame
// carry it first. A first match searched the whole row, and a wrong one there
// is more often nearer than the truth (most of the row lies at larger
// disparities than most of a scene): such edges shortened the tracked
// forward step, the confirmed ones not. The others fill what is left of the
// tracker's budget.
void Detector::select_tracked_edges() {
  tracked_.clear();
  unconfirmed_.clear();
  for (const DetectedEdge& e : previous_)
    if (e.rho > 0 && e.sigma < mode_.track_max_sigma)
      (e.frames >= mode_.track_min_frames ? tracked_ : unconfirmed_)
          .push_back({Eigen::Vector2d(e.sx, e.sy), Eigen::Vector2d(e.gx, e.gy), {e.rho, e.sigma * e.sigma}});
  // A few thousand edges spread over the image carry the pose as well as all
  // of them (the edge term is capped at effective_edges anyway); more only cost time.
  const int budget = config_.tracker.max_edges;
  if (budget == 0) {
    tracked_.insert(tracked_.end(), unconfirmed_.begin(), unconfirmed_.end());
  } else if (static_cast<int>(tracked_.size()) >= budget) {
    keep_spread(tracked_, budget);
  } else {
    keep_spread(unconfirmed_, budget - static_cast<int>(tracked_.size()));
    tracked_.insert(tracked_.end(), unconfirmed_.begin(), unconfirmed_.end());
  }
}

void Detector::propagate_depths(const Eigen::Isometry3d& T, std::vector<DetectedEdge>& edges,
                                std::vector<InverseDepth>& state) {
  land_previous_edges(T, edges);
  const double cos_max = cos_deg(config_.search.max_angle_deg);
  const int n = static_cast<int>(previous_.size());
  const int W = geometry_.width;
  const int* squared = field_.squared.ptr<int>(0);
  const int* nearest = field_.nearest.ptr<int>(0);
  const int counted = T.translation().norm() >= config_.count_min_step_m ? 1 : 0;
  std::vector<int>& holder = holder_;  // which old edge holds each new one (-1: none)
  holder.assign(edges.size(), -1);
  for (int i = 0; i < n; ++i) {
    const Moved& m = moved_[i];
    if (m.onto < 0) continue;
    // Two old edges on one new one: the more certain wins (the first on a tie).
    if (state[m.onto].rho > 0 && state[m.onto].variance <= m.estimate.variance) continue;
    state[m.onto] = m.estimate;
    holder[m.onto] = i;
    edges[m.onto].frames = previous_[i].frames + counted;
  }
  // An old edge left without a new one (beaten to its nearest, or its
  // nearest turned the other way) takes a free new edge beside the pixel it
  // landed in: a still camera's edges move between neighbouring pixels
  // with the image noise, and each one left out would start afresh, its
  // depth searched over the whole row, where a repeated texture matches.
  // The new edge in a pixel (-1: none): the distance field's nearest, at distance 0.
  const auto edge_at = [&](int pixel) { return squared[pixel] == 0 ? nearest[pixel] : -1; };
  for (int i = 0; i < n; ++i) {
    const Moved& m = moved_[i];
    if (m.pixel < 0 || (m.onto >= 0 && holder[m.onto] == i)) continue;
    const int px = m.pixel % W, py = m.pixel / W;
    for (int k = 0; k < 9; ++k) {
      const int qx = px + k % 3 - 1, qy = py + k / 3 - 1;
      if (qx < 0 || qy < 0 || qx >= W || qy >= geometry_.height) continue;
      const int j = edge_at(qy * W + qx);
      if (j < 0 || holder[j] >= 0 || state[j].rho > 0 ||
          !gradients_agree(previous_[i].gx, previous_[i].gy, edges[j].gx, edges[j].gy, cos_max))
        continue;
      state[j] = m.estimate;
      holder[j] = i;
      edges[j].frames = previous_[i].frames + counted;
      break;
    }
  }
}

// Each old edge's landing, over the cores (moved_): the pixel it lands in,
// and the new edge there when one is near enough and turned its way.
void Detector::land_previous_edges(const Eigen::Isometry3d& T, const std::vector<DetectedEdge>& edges) {
  const double radius_sq = config_.propagate_match_px * config_.propagate_match_px;
  const double cos_max = cos_deg(config_.search.max_angle_deg);
  const int n = static_cast<int>(previous_.size());
  moved_.resize(previous_.size());
  const int W = geometry_.width;
  const int* squared = field_.squared.ptr<int>(0);
  const int* nearest = field_.nearest.ptr<int>(0);
  // First where each lands (the pixel, kept in `onto`), then the field and
  // the new edges read there, those of a few edges ahead fetched early: the
  // landings scatter over the field (7 MB at 1280x720), and every read
  // there had waited for memory.
  for_each_range(glue_threads_, n, 0, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const DetectedEdge& e = previous_[i];
      Moved& m = moved_[i];
      m.onto = m.pixel = -1;
      if (!(e.rho > 0)) continue;
      const Propagated p = propagate({double(e.sx), double(e.sy)}, {e.rho, e.sigma * e.sigma}, T, geometry_,
                                     config_.process_sigma);
      if (!p.valid) continue;
      const int ix = static_cast<int>(std::lround(p.pixel.x())), iy = static_cast<int>(std::lround(p.pixel.y()));
      if (ix < 0 || iy < 0 || ix >= W || iy >= geometry_.height) continue;
      m.onto = m.pixel = iy * W + ix, m.estimate = p.estimate;
    }
  });
  constexpr int kFieldAhead = 16, kEdgeAhead = 8;
  for_each_range(glue_threads_, n, 0, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      if (i + kFieldAhead < end && moved_[i + kFieldAhead].onto >= 0) {
        __builtin_prefetch(squared + moved_[i + kFieldAhead].onto);
        __builtin_prefetch(nearest + moved_[i + kFieldAhead].onto);
      }
      if (i + kEdgeAhead < end && moved_[i + kEdgeAhead].onto >= 0 && nearest[moved_[i + kEdgeAhead].onto] >= 0)
        __builtin_prefetch(&edges[static_cast<std::size_t>(nearest[moved_[i + kEdgeAhead].onto])]);
      Moved& m = moved_[i];
      if (m.onto < 0) continue;
      const int at = m.onto;
      m.onto = -1;
      if (squared[at] > radius_sq) continue;
      const int j = nearest[at];
      if (j < 0 || !gradients_agree(previous_[i].gx, previous_[i].gy, edges[j].gx, edges[j].gy, cos_max)) continue;
      m.onto = j;
    }
  });
}

// Forward motion gives one frame little parallax: the temporal search looks a
// few frames back, and twice, four times as far for the edges that need it
// (temporal_update), each baseline with the covariance of the steps since.
void Detector::make_baselines(const Step& step, const Eigen::Isometry3d& T_new_start) {
  const int shortest = std::max(1, mode_.temporal_frames);
  const int longest = std::max(shortest, mode_.temporal_long_frames);
  const int kept = static_cast<int>(past_.size());
  baselines_.clear();
  for (int back = std::min(shortest, kept); back <= std::min(longest, kept); back *= 2) {
    PastFrame& earlier = past_[static_cast<std::size_t>(kept - back)];
    // The steps since the earlier frame, each turned into the new frame's axes.
    Eigen::Matrix3d translation_covariance = step.translation_covariance, rotation_covariance = step.rotation_covariance;
    for (int k = kept - back + 1; k < kept; ++k) {
      const Eigen::Matrix3d R = (T_new_start * past_[k].T_frame_start.inverse()).linear();
      translation_covariance += R * past_[k].step_covariance * R.transpose();
      rotation_covariance += R * past_[k].step_rotation_covariance * R.transpose();
    }
    baselines_.push_back(
        baseline_to(earlier, T_new_start * earlier.T_frame_start.inverse(), translation_covariance, rotation_covariance));
    if (back < shortest) break;  // the run's first frames: as far back as there is
  }
}

void Detector::label_and_alarm(const StereoInput& frame, std::vector<DetectedEdge>& edges, FrameResult& r) {
  std::vector<LabelEdge>& label_in = label_in_;
  std::vector<std::size_t>& which = labelled_;
  label_in.clear();
  which.clear();
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (edges[i].rho > 0) {
      label_in.push_back({edges[i].x, edges[i].y, edges[i].rho, edges[i].sigma, edges[i].frames});
      which.push_back(i);
    }
  std::vector<bool>& obstacle = obstacle_;
  const int labelled = label_obstacles(label_in, geometry_, config_.volume, mode_.labels, obstacle, label_workspace_);
  // The alarm and the nearest obstacle come from Algorithm 1's labels (the
  // grown ones' depths are vaguer); the mask and the count hold all.
  double nearest = 1e30;
  for (std::size_t k = 0; k < which.size(); ++k) {
    if (!obstacle[k]) continue;
    DetectedEdge& e = edges[which[k]];
    e.obstacle = true;
    ++r.obstacle_edges;
    if (!label_workspace_.grown[k]) nearest = std::min(nearest, geometry_.back_project(e.sx, e.sy, 1.0 / e.rho).norm());
  }
  if (labelled) r.nearest_obstacle_m = nearest;
  r.vision_alarm = labelled >= mode_.alarm_edges;
  r.sonar_alarm = sonar_alarm(frame);
  r.alarm = r.vision_alarm || r.sonar_alarm;
}

// The frame becomes the previous one, and the newest the temporal search looks into.
void Detector::remember(const StereoInput& frame, const std::vector<DetectedEdge>& edges,
                        const Eigen::Isometry3d& T_new_start, const Step& step) {
  const int n = static_cast<int>(edges.size());
  previous_.resize(edges.size());
  for_each_range(glue_threads_, n, 0, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) previous_[i] = edges[i];
  });
  const std::size_t keep = std::max({1, mode_.temporal_frames, mode_.temporal_long_frames});
  PastFrame now;
  if (past_.size() >= keep) {  // recycle the oldest list's buffer
    now = std::move(past_.front());
    past_.pop_front();
  }
  std::swap(now.edges, left_edges_.edges);
  now.number = frame_number_++;
  now.strong = left_edges_.strong;
  now.device_tag = left_edges_.device_tag;
  now.T_frame_start = T_new_start;
  now.step_covariance = step.translation_covariance;
  now.step_rotation_covariance = step.rotation_covariance;
  past_.push_back(std::move(now));
  previous_t_ = frame.t;
  have_previous_ = true;
  frame.left.copyTo(previous_left_);
}

}  // namespace thinobs
