#include <cmath>
#include <numeric>

#include "stages/stages.hpp"

namespace thinobs {

namespace {

// A Gaussian of the given sigma, 3 sigma each side, quantised to taps summing to 256.
std::vector<int> gaussian_taps(double sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<double> g(2 * radius + 1);
  for (int i = -radius; i <= radius; ++i) g[i + radius] = std::exp(-0.5 * i * i / (sigma * sigma));
  const double sum = std::accumulate(g.begin(), g.end(), 0.0);
  std::vector<int> taps(g.size());
  int total = 0;
  for (std::size_t i = 0; i < g.size(); ++i) total += taps[i] = static_cast<int>(std::lround(g[i] / sum * 256));
  taps[radius] += 256 - total;  // the centre takes the rounding, so the blur keeps the mean
  return taps;
}

std::int32_t squared_threshold(double grey_per_px) {
  const double g = grey_per_px * EdgePlan::kGradientScale;
  return static_cast<std::int32_t>(std::min(2.0e9, std::round(g * g)));
}

}  // namespace

EdgePlan edge_plan(const EdgeParams& p) {
  EdgePlan plan;
  plan.taps0 = gaussian_taps(p.sigma0);
  plan.taps1 = gaussian_taps(p.sigma0 * p.sigma_ratio);
  plan.high_sq = squared_threshold(p.high_threshold);
  plan.low_sq = squared_threshold(std::min(p.low_threshold, p.high_threshold));
  plan.line_boost = p.line_boost != 0 ? 1 : 0;
  plan.boost_floor_sq = squared_threshold(std::max(0.0, p.boost_floor));
  return plan;
}

void clip_to_image(SearchRequest& r, int width, int height) {
  if (!(r.t_max >= r.t_min) || r.t_min != std::floor(r.t_min) || !std::isfinite(r.origin_x) ||
      !std::isfinite(r.origin_y))
    return;
  const double last_step = std::floor(static_cast<double>(r.t_max) - r.t_min);
  double lo = 0, hi = last_step;  // the steps k kept, t = t_min + k
  // A step's pixel is inside along an axis when origin + t dir lies in
  // [-0.5, n - 0.5); kept: [-1.5, n + 0.5].
  const auto keep_inside = [&](double origin, double dir, int n) {
    const double a = -1.5 - origin, b = n + 0.5 - origin;
    if (dir == 0) {
      if (a > 0 || b < 0) hi = -1;
      return;
    }
    const double k0 = a / dir - r.t_min, k1 = b / dir - r.t_min;
    lo = std::max(lo, std::floor(std::min(k0, k1)));
    hi = std::min(hi, std::ceil(std::max(k0, k1)));
  };
  keep_inside(r.origin_x, r.dir_x, width);
  keep_inside(r.origin_y, r.dir_y, height);
  if (hi < lo) {
    r.t_max = r.t_min - 1;  // nothing to walk
    return;
  }
  const float t_min = r.t_min;
  r.t_min = static_cast<float>(t_min + lo);
  r.t_max = static_cast<float>(t_min + hi);
}

const EdgeMap& with_host_pixels(const EdgeMap& map, EdgeMap& scratch) {
  if (map.host_pixels) return map;
  scratch.mask.create(map.mask.rows, map.mask.cols);
  scratch.index.create(map.mask.rows, map.mask.cols);
  scratch.mask.setTo(0);
  scratch.index.setTo(-1);
  scratch.edges = map.edges;
  for (std::size_t i = 0; i < map.edges.size(); ++i) {
    const EdgePixel& e = map.edges[i];
    scratch.mask(e.y, e.x) = 255, scratch.index(e.y, e.x) = static_cast<int>(i);
  }
  scratch.strong = map.strong;
  scratch.device_tag = 0;  // not the device's copy: a map of its own
  scratch.host_pixels = true;
  return scratch;
}

}  // namespace thinobs
