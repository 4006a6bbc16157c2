#include "host/estimation/image_noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numeric>

namespace thinobs {

double image_noise_sigma(const cv::Mat1b& image, std::vector<int>& histogram) {
  const int W = image.cols, H = image.rows;
  if (W < 3 || H < 3) return 0;
  // |r| is an integer up to 16 * 255: a histogram gives its quantile without a sort.
  histogram.assign(16 * 255 + 1, 0);
  long count = 0;
  // Every other pixel of every other row: enough for a quantile, a quarter of the work.
  for (int y = 1; y + 1 < H; y += 2) {
    const std::uint8_t *a = image.ptr<std::uint8_t>(y - 1), *b = image.ptr<std::uint8_t>(y), *c = image.ptr<std::uint8_t>(y + 1);
    for (int x = 1; x + 1 < W; x += 2) {
      const int r = (a[x - 1] - 2 * a[x] + a[x + 1]) - 2 * (b[x - 1] - 2 * b[x] + b[x + 1]) + (c[x - 1] - 2 * c[x] + c[x + 1]);
      ++histogram[static_cast<std::size_t>(std::abs(r))];
    }
    count += (W - 1) / 2;
  }
  // The quarter quantile of |r| (the value at rank floor(0.25 (n - 1))), r ~
  // N(0, (6 sigma)^2): 0.3186 of its sigma (the normal's 62.5 % point).
  constexpr double kQuantile = 0.25, kQuantileOverSigma = 0.31864;
  const long rank = static_cast<long>(kQuantile * static_cast<double>(count - 1));
  long below = 0;
  std::size_t value = 0;
  while (below + histogram[value] <= rank) below += histogram[value++];
  return static_cast<double>(value) / (6.0 * kQuantileOverSigma);
}

double gradient_noise_sigma(double image_sigma, const EdgePlan& plan) {
  const std::vector<int>& t = plan.taps0;
  const double sum = std::accumulate(t.begin(), t.end(), 0.0);
  const int n = static_cast<int>(t.size());
  const auto tap = [&](int i) { return i < 0 || i >= n ? 0.0 : t[i] / sum; };
  // gx = (b(x+1) - b(x-1)) / 2 of the separable blur b: along x the taps'
  // difference, along y the taps themselves.
  double along = 0, across = 0;
  for (int i = -1; i <= n; ++i) along += std::pow((tap(i - 1) - tap(i + 1)) / 2, 2);
  for (int i = 0; i < n; ++i) across += tap(i) * tap(i);
  return image_sigma * std::sqrt(along * across);
}

}  // namespace thinobs
