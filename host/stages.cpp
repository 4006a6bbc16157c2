#include <cmath>
#include <numeric>

#include "host/stages.hpp"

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
  return plan;
}

}  // namespace thinobs
