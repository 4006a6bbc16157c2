// The frame's noise estimate and the floor it puts under the flank boost.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "host/estimation/image_noise.hpp"
#include "ref/edges.hpp"

using namespace thinobs;

namespace {

// A shaded wall (a slow ramp and a few steps of texture) with Gaussian noise of `sigma`.
cv::Mat1b noisy_wall(int w, int h, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, sigma);
  cv::Mat1b m(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double shade = 90 + 40.0 * x / w + ((x / 37 + y / 29) % 2 ? 20 : 0);
      m(y, x) = cv::saturate_cast<uchar>(shade + noise(rng));
    }
  return m;
}

}  // namespace

TEST(ImageNoise, EstimatesTheSensorNoiseOfAShadedTexturedWall) {
  std::vector<int> scratch;
  for (const double sigma : {1.0, 2.5, 6.0}) {
    const double seen = image_noise_sigma(noisy_wall(320, 240, sigma, 3), scratch);
    EXPECT_NEAR(seen, sigma, 0.15 * sigma + 0.2) << "noise " << sigma;
  }
  EXPECT_LT(image_noise_sigma(noisy_wall(320, 240, 0.0, 3), scratch), 0.2) << "a clean image";
}

TEST(ImageNoise, GradientNoiseMatchesTheEdgesStagesGradientOnNoise) {
  // The central difference of the finer blur, measured on pure noise.
  const double sigma = 4.0;
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(128, sigma);
  cv::Mat1b img(200, 200);
  for (auto& v : img) v = cv::saturate_cast<uchar>(noise(rng));
  const EdgePlan plan = edge_plan({});
  const cv::Mat1w b = ref::blur(img, plan.taps0);
  double sum2 = 0;
  int n = 0;
  for (int y = 10; y < 190; ++y)
    for (int x = 10; x < 190; ++x) {
      const double gx = (b(y, x + 1) - b(y, x - 1)) / EdgePlan::kGradientScale;
      sum2 += gx * gx, ++n;
    }
  EXPECT_NEAR(std::sqrt(sum2 / n), gradient_noise_sigma(sigma, plan), 0.1 * gradient_noise_sigma(sigma, plan));
}

TEST(ImageNoise, NoiseCrossingsAreNotBoostedAboveTheFloorWhileAWireStill) {
  // A bare noisy wall at thresholds low enough for the noise's strongest
  // crossings: boosted, noise crossings with an opposite one close by pass
  // by the hundred; with the floor at 3 sigmas of the gradient noise few do,
  // and a one-pixel wire 30 levels dark on the same wall is still kept.
  const double sigma = 2.0;
  cv::Mat1b wall(120, 160, uchar(120));
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0, sigma);
  for (auto& v : wall) v = cv::saturate_cast<uchar>(120 + noise(rng));
  cv::Mat1b wired = wall.clone();
  for (int y = 0; y < wired.rows; ++y) wired(y, 80) = cv::saturate_cast<uchar>(wired(y, 80) - 30);
  EdgeParams p;
  p.high_threshold = 6 * gradient_noise_sigma(sigma, edge_plan(p));
  p.low_threshold = p.high_threshold / 2;
  EdgeMap bare, floored, wire;
  ref::edges(wall, edge_plan(p), bare);
  std::vector<int> scratch;
  p.boost_floor = p.noise_floor_sigmas * gradient_noise_sigma(image_noise_sigma(wall, scratch), edge_plan(p));
  ref::edges(wall, edge_plan(p), floored);
  ref::edges(wired, edge_plan(p), wire);
  EXPECT_GT(bare.edges.size(), 300u);
  EXPECT_LT(floored.edges.size(), bare.edges.size() / 5);
  int on_wire = 0;
  for (const auto& e : wire.edges) on_wire += std::abs(e.x - 80) <= 2;
  EXPECT_GT(on_wire, 2 * 100) << "both flanks, nearly all down the wire";
}
