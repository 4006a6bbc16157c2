#include "tools/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace thinobs::eval {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool known(float g) { return std::isfinite(g) && g != 0.0f; }

// The offsets (dx, dy) with dx^2 + dy^2 <= 4: "within 2 px".
const std::vector<cv::Point>& within_two() {
  static const std::vector<cv::Point> offsets = [] {
    std::vector<cv::Point> o;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx)
        if (dx * dx + dy * dy <= 4) o.emplace_back(dx, dy);
    return o;
  }();
  return offsets;
}

Eigen::Vector3d back_project_gt(const RectifiedGeometry& g, int x, int y, float gt) {
  return g.back_project(x, y, g.disparity_to_depth(gt));
}

}  // namespace

const std::vector<double>& tau1_sweep() {
  static const std::vector<double> t = {0.25, 0.5, 0.75, 1, 1.5, 2, 3, 4, 6, 8, 12, 16, 24, 32, kInf};
  return t;
}

const std::vector<double>& completeness_taus() {
  static const std::vector<double> t = {0.5, 1, 2, 3, 5, 10};
  return t;
}

void ErrorStats::add(double err) {
  if (bins_.empty()) bins_.assign(kBinsPerPx * kMaxPx + 1, 0);
  const double b = std::floor(err * kBinsPerPx);
  bins_[b >= kBinsPerPx * kMaxPx ? kBinsPerPx * kMaxPx : static_cast<std::size_t>(b)]++;
  ++count_;
  if (err < 1) ++below1_;
  if (err < 3) ++below3_;
}

void ErrorStats::merge(const ErrorStats& o) {
  if (o.count_ == 0) return;
  if (bins_.empty()) bins_.assign(o.bins_.size(), 0);
  for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += o.bins_[i];
  count_ += o.count_, below1_ += o.below1_, below3_ += o.below3_;
}

std::optional<double> ErrorStats::median() const {
  if (count_ == 0) return std::nullopt;
  const double half = count_ / 2.0;
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    if (seen + bins_[i] >= half && bins_[i] > 0) {
      if (i + 1 == bins_.size()) return static_cast<double>(kMaxPx);  // at least this
      // Linear within the bin.
      const double frac = (half - seen) / bins_[i];
      return (i + frac) / kBinsPerPx;
    }
    seen += bins_[i];
  }
  return std::nullopt;
}

std::optional<double> ErrorStats::share_below(double limit) const {
  if (count_ == 0) return std::nullopt;
  return static_cast<double>(limit <= 1 ? below1_ : below3_) / count_;
}

Accumulator::Accumulator()
    : tp(tau1_sweep().size()), fp(tau1_sweep().size()), fn(tau1_sweep().size()), tn(tau1_sweep().size()),
      covered(completeness_taus().size()) {}

void Accumulator::merge(const Accumulator& o) {
  frames_scored += o.frames_scored;
  for (std::size_t k = 0; k < tp.size(); ++k) tp[k] += o.tp[k], fp[k] += o.fp[k], fn[k] += o.fn[k], tn[k] += o.tn[k];
  edge_pixels += o.edge_pixels;
  covered_any += o.covered_any;
  for (std::size_t k = 0; k < covered.size(); ++k) covered[k] += o.covered[k];
  obstacle.merge(o.obstacle);
  background.merge(o.background);
  volume_pixels += o.volume_pixels, volume_recalled += o.volume_recalled;
  label_pixels += o.label_pixels, label_correct += o.label_correct;
}

void score_frame(const FrameInput& in, const RectifiedGeometry& geometry, const Volume& volume, Accumulator& acc) {
  const int W = in.gt_disparity.cols, H = in.gt_disparity.rows;
  const cv::Mat1f& gt = in.gt_disparity;
  const auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < W && y < H; };
  const auto obstacle = [&](int x, int y) { return in.gt_obstacle(y, x) > 127; };
  const auto predicted = [&](int x, int y) { return !in.disparity.empty() && std::isfinite(in.disparity(y, x)); };

  // E: obstacle pixels with a non-obstacle 8-neighbour inside the image, and a known gt.
  cv::Mat1b is_edge(H, W, uchar(0));
  std::vector<float> edge_values;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!obstacle(x, y) || !known(gt(y, x))) continue;
      bool border = false;
      for (int dy = -1; dy <= 1 && !border; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if ((dx || dy) && inside(x + dx, y + dy) && !obstacle(x + dx, y + dy)) border = true;
      if (!border) continue;
      is_edge(y, x) = 1;
      edge_values.push_back(gt(y, x));
    }
  std::sort(edge_values.begin(), edge_values.end());
  const bool any_edge = !edge_values.empty();
  cv::Mat1f dist;
  if (any_edge) {
    cv::Mat1b not_edge = is_edge == 0;
    cv::distanceTransform(not_edge, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  }
  // min over E within 2 px of (x, y) of |u - gt(q)|, inf when none.
  const auto nearby_error = [&](int x, int y, double u) {
    double best = kInf;
    for (const cv::Point& o : within_two()) {
      const int qx = x + o.x, qy = y + o.y;
      if (inside(qx, qy) && is_edge(qy, qx)) best = std::min(best, std::abs(u - gt(qy, qx)));
    }
    return best;
  };
  const auto frame_error = [&](double u) {  // min over all of E
    if (!any_edge) return kInf;
    const auto it = std::lower_bound(edge_values.begin(), edge_values.end(), static_cast<float>(u));
    double best = kInf;
    if (it != edge_values.end()) best = std::min(best, std::abs(u - *it));
    if (it != edge_values.begin()) best = std::min(best, std::abs(u - *(it - 1)));
    return best;
  };

  const auto& taus = tau1_sweep();
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!predicted(x, y)) continue;
      const double u = in.disparity(y, x);
      const double d = any_edge ? dist(y, x) : kInf;
      // Section 1.
      const bool near = d < kTau0;
      const double s = near ? nearby_error(x, y, u) : frame_error(u);
      for (std::size_t k = 0; k < taus.size(); ++k) {
        const bool match = s < taus[k];
        if (near) (match ? acc.tp[k] : acc.fn[k])++;
        else (match ? acc.fp[k] : acc.tn[k])++;
      }
      // Section 3.
      if (d <= 2.0) {
        acc.obstacle.add(near ? s : nearby_error(x, y, u));
      } else {
        double best = kInf;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int rx = x + dx, ry = y + dy;
            if (inside(rx, ry) && !obstacle(rx, ry) && known(gt(ry, rx))) best = std::min(best, std::abs(u - gt(ry, rx)));
          }
        if (std::isfinite(best)) acc.background.add(best);
      }
    }

  // Sections 2 and 4 over E.
  const auto& ctaus = completeness_taus();
  const auto labelled_near = [&](int x, int y) {
    if (in.labels.empty()) return false;
    for (const cv::Point& o : within_two()) {
      const int lx = x + o.x, ly = y + o.y;
      if (inside(lx, ly) && in.labels(ly, lx) > 127) return true;
    }
    return false;
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!is_edge(y, x)) continue;
      ++acc.edge_pixels;
      double best = kInf;
      for (const cv::Point& o : within_two()) {
        const int px = x + o.x, py = y + o.y;
        if (inside(px, py) && predicted(px, py)) best = std::min(best, std::abs(double(in.disparity(py, px)) - gt(y, x)));
      }
      for (std::size_t k = 0; k < ctaus.size(); ++k)
        if (best < ctaus[k]) ++acc.covered[k];
      if (best < kInf) ++acc.covered_any;
      if (volume.contains(back_project_gt(geometry, x, y, gt(y, x)))) {
        ++acc.volume_pixels;
        if (labelled_near(x, y)) ++acc.volume_recalled;
      }
    }
  if (!in.labels.empty()) {
    const Volume grown = volume.grown(0.10);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        if (in.labels(y, x) <= 127) continue;
        ++acc.label_pixels;
        bool correct = false;
        for (int dy = -1; dy <= 1 && !correct; ++dy)
          for (int dx = -1; dx <= 1 && !correct; ++dx) {
            const int rx = x + dx, ry = y + dy;
            if (inside(rx, ry) && known(gt(ry, rx)) && grown.contains(back_project_gt(geometry, rx, ry, gt(ry, rx))))
              correct = true;
          }
        if (correct) ++acc.label_correct;
      }
  }
  ++acc.frames_scored;
}

std::optional<double> AlarmScore::hit_rate() const {
  if (hit_frames == 0) return std::nullopt;
  return static_cast<double>(hits) / hit_frames;
}
std::optional<double> AlarmScore::false_alarm_rate() const {
  if (quiet_frames == 0) return std::nullopt;
  return static_cast<double>(false_alarms) / quiet_frames;
}

AlarmScore score_alarms(const std::vector<GroundTruthFrame>& gt, const std::vector<ResultFrame>& run, const Volume& volume) {
  std::vector<bool> alarm(gt.size(), false);  // a frame missing from the run counts as no alarm
  {
    std::size_t j = 0;
    for (std::size_t i = 0; i < gt.size(); ++i) {
      while (j < run.size() && run[j].t < gt[i].t) ++j;
      if (j < run.size() && run[j].t == gt[i].t) alarm[i] = run[j].alarm;
    }
  }
  AlarmScore a;
  bool first_run_done = false;
  for (std::size_t i = 0; i < gt.size();) {
    if (!gt[i].obstacle_in_volume) {
      const double near = gt[i].nearest_anything_m;
      if (!gt[i].anything_in_volume && (std::isnan(near) || near > volume.z_max + 0.25)) {
        ++a.quiet_frames;
        if (alarm[i]) ++a.false_alarms;
      }
      ++i;
      continue;
    }
    // A run of frames with an obstacle in the volume: [i, end).
    std::size_t end = i;
    while (end < gt.size() && gt[end].obstacle_in_volume) ++end;
    bool any_alarm = false, too_close = false;
    for (std::size_t k = i; k < end; ++k) {
      any_alarm = any_alarm || alarm[k];
      too_close = too_close || gt[k].nearest_obstacle_m < volume.z_min;
      if (k - i >= 3) {  // the first 3 frames give a new obstacle's depth time to settle
        ++a.hit_frames;
        if (alarm[k]) ++a.hits;
      }
    }
    if ((end == gt.size() || too_close) && !any_alarm) ++a.collisions;
    if (!first_run_done) {
      // First alarm while the obstacle is in view on its way in, or once it is inside.
      a.has_obstacle_run = true;
      for (std::size_t k = 0; k < end; ++k)
        if (alarm[k] && std::isfinite(gt[k].nearest_obstacle_m)) {
          a.first_alarm_m = gt[k].nearest_obstacle_m;
          break;
        }
      first_run_done = true;
    }
    i = end;
  }
  return a;
}

AlarmScore pool(const std::vector<AlarmScore>& seqs) {
  AlarmScore p;
  std::vector<double> firsts;
  for (const auto& s : seqs) {
    p.hit_frames += s.hit_frames, p.hits += s.hits, p.quiet_frames += s.quiet_frames, p.false_alarms += s.false_alarms;
    p.collisions += s.collisions;
    p.has_obstacle_run = p.has_obstacle_run || s.has_obstacle_run;
    if (s.first_alarm_m) firsts.push_back(*s.first_alarm_m);
  }
  if (!firsts.empty()) {
    std::sort(firsts.begin(), firsts.end());
    const std::size_t n = firsts.size();
    p.first_alarm_m = n % 2 ? firsts[n / 2] : 0.5 * (firsts[n / 2 - 1] + firsts[n / 2]);
  }
  return p;
}

PrCurve pr_curve(const Accumulator& acc) {
  PrCurve c;
  const auto& taus = tau1_sweep();
  std::vector<std::array<double, 2>> valid;  // (recall, precision)
  for (std::size_t k = 0; k < taus.size(); ++k) {
    PrPoint p{taus[k], {}, {}};
    if (acc.tp[k] + acc.fp[k] > 0) p.precision = static_cast<double>(acc.tp[k]) / (acc.tp[k] + acc.fp[k]);
    if (acc.tp[k] + acc.fn[k] > 0) p.recall = static_cast<double>(acc.tp[k]) / (acc.tp[k] + acc.fn[k]);
    if (p.precision && p.recall) valid.push_back({*p.recall, *p.precision});
    c.points.push_back(p);
  }
  if (valid.empty()) return c;
  // From recall 0 to the first point, its precision held flat; then trapezoids.
  double area = valid.front()[0] * valid.front()[1];
  for (std::size_t i = 1; i < valid.size(); ++i)
    area += (valid[i][0] - valid[i - 1][0]) * 0.5 * (valid[i][1] + valid[i - 1][1]);
  c.aucpr = area;
  c.recall_range = std::array<double, 2>{valid.front()[0], valid.back()[0]};
  return c;
}

}  // namespace thinobs::eval
