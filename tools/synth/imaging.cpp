#include "tools/synth/imaging.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tools/synth/texture.hpp"

namespace thinobs::synth {

namespace {

// Box-Muller from two counter-based uniforms: the same noise on any thread count.
double gaussian(std::uint64_t seed, std::uint64_t index) {
  const double u1 = std::max(1e-12, hash01(seed, index, 1)), u2 = hash01(seed, index, 2);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

// The light that reaches the sensor: the lens's blur, then its fall-off
// towards the corners (1 - v r^2 with r = 1 at a corner, the first term of cos^4).
cv::Mat1f through_lens(const cv::Mat1f& radiance, const Imaging& im) {
  if (im.lens_blur_px <= 0 && im.vignetting <= 0) return radiance;
  cv::Mat1f out = radiance.clone();
  if (im.lens_blur_px > 0) cv::GaussianBlur(radiance, out, cv::Size(), im.lens_blur_px, im.lens_blur_px, cv::BORDER_REFLECT);
  if (im.vignetting > 0) {
    const double cx = (out.cols - 1) / 2.0, cy = (out.rows - 1) / 2.0, r2_corner = cx * cx + cy * cy;
    for (int y = 0; y < out.rows; ++y)
      for (int x = 0; x < out.cols; ++x)
        out(y, x) *= static_cast<float>(1 - im.vignetting * ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2_corner);
  }
  return out;
}

}  // namespace

double exposure_gain(const cv::Mat1f& radiance, const Imaging& im) {
  // The response bends the mean; the target is the linear signal's mean that gives mean_grey.
  // The gain's least value (0.7 for a linear response) moves with it.
  const double target = im.gamma == 1 ? im.mean_grey : 255.0 * std::pow(im.mean_grey / 255.0, im.gamma);
  return std::clamp(target / std::max(1.0, cv::mean(through_lens(radiance, im))[0]), 0.7 * target / im.mean_grey, 3.0);
}

cv::Mat1b expose(const cv::Mat1f& radiance, double gain, const Imaging& im, std::uint64_t seed) {
  const cv::Mat1f light = through_lens(radiance, im);
  cv::Mat1b out(light.size());
  for (int y = 0; y < light.rows; ++y)
    for (int x = 0; x < light.cols; ++x) {
      const double v = light(y, x) * gain;
      const double sigma = std::sqrt(im.read_noise * im.read_noise + im.shot_noise * v);  // read + shot noise
      double signal = v + sigma * gaussian(seed, std::uint64_t(y) * light.cols + x);
      if (im.gamma != 1) signal = 255.0 * std::pow(std::clamp(signal / 255.0, 0.0, 1.0), 1.0 / im.gamma);
      out(y, x) = cv::saturate_cast<uchar>(std::lround(signal));
    }
  if (im.jpeg_quality > 0) {
    std::vector<uchar> bytes;
    cv::imencode(".jpg", out, bytes, {cv::IMWRITE_JPEG_QUALITY, im.jpeg_quality});
    out = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  }
  return out;
}

}  // namespace thinobs::synth
