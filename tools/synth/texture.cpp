#include "tools/synth/texture.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "host/report.hpp"

namespace thinobs::synth {

namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double lattice(std::int64_t i, std::int64_t j, std::uint64_t seed) {
  return hash01(static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j), seed) * 2.0 - 1.0;
}

double value_noise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx), j = static_cast<std::int64_t>(fy);
  double tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);  // smoothstep: no creases at cell borders
  ty = ty * ty * (3 - 2 * ty);
  const double a = lattice(i, j, seed), b = lattice(i + 1, j, seed);
  const double c = lattice(i, j + 1, seed), d = lattice(i + 1, j + 1, seed);
  return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
}

double clamp01(double v) { return v < 0 ? 0 : (v > 1 ? 1 : v); }

}  // namespace

double hash01(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  const std::uint64_t h = mix(a ^ mix(b ^ mix(c)));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

double fractal_noise(double x, double y, std::uint64_t seed) {
  double sum = 0, amp = 0.5, norm = 0;
  for (int o = 0; o < 4; ++o) {
    sum += amp * value_noise(x, y, seed + 977 * o);
    norm += amp;
    x = x * 2.03 + 17.1;
    y = y * 2.03 - 5.3;
    amp *= 0.5;
  }
  return sum / norm;
}

double Texture::albedo(const Eigen::Vector2d& uv) const {
  const double u = uv.x() / scale, v = uv.y() / scale;
  double pattern = 0;  // in [-1, 1]
  switch (kind) {
    case Kind::uniform:
      return base;
    case Kind::noise:
      pattern = fractal_noise(u, v, seed);
      break;
    case Kind::checker:
      pattern = ((static_cast<std::int64_t>(std::floor(u)) + static_cast<std::int64_t>(std::floor(v))) & 1) ? 1 : -1;
      break;
    case Kind::stripes: {  // planks: bands with a grain of noise
      const double band = std::floor(v);
      pattern = 0.6 * (hash01(static_cast<std::uint64_t>(static_cast<std::int64_t>(band)), 7, seed) * 2 - 1) +
                0.4 * fractal_noise(u * 0.2, v * 4.0, seed);
      break;
    }
    case Kind::bricks: {
      const double row = std::floor(v * 2);
      const double uu = u + (static_cast<std::int64_t>(row) & 1) * 0.5;
      const double fu = uu - std::floor(uu), fv = v * 2 - row;
      const bool mortar = fu < 0.04 || fv < 0.08;
      pattern = mortar ? 1.0
                       : -0.3 + 0.4 * (hash01(static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(uu))),
                                              static_cast<std::uint64_t>(static_cast<std::int64_t>(row)), seed) -
                                       0.5) +
                             0.2 * fractal_noise(u * 3, v * 3, seed);
      break;
    }
    case Kind::image: {
      const cv::Mat& img = *image;
      double px = u * img.cols, py = v * img.cols;  // square pixels, `scale` metres per image width
      px -= std::floor(px / img.cols) * img.cols;
      py -= std::floor(py / img.rows) * img.rows;
      const int x0 = static_cast<int>(px) % img.cols, y0 = static_cast<int>(py) % img.rows;
      const int x1 = (x0 + 1) % img.cols, y1 = (y0 + 1) % img.rows;
      const double ax = px - std::floor(px), ay = py - std::floor(py);
      const double val = (img.at<float>(y0, x0) * (1 - ax) + img.at<float>(y0, x1) * ax) * (1 - ay) +
                         (img.at<float>(y1, x0) * (1 - ax) + img.at<float>(y1, x1) * ax) * ay;
      return clamp01(base + contrast * (val * 2 - 1));
    }
  }
  return clamp01(base + contrast * pattern);
}

double Texture::mean_albedo() const {
  if (kind != Kind::image) return base;
  return clamp01(base + contrast * (cv::mean(*image)[0] * 2 - 1));
}

Texture Texture::uniform(double base) { return Texture{Kind::uniform, base, 0, 1, 1, {}}; }
Texture Texture::noise(double base, double contrast, double scale, std::uint64_t seed) {
  return Texture{Kind::noise, base, contrast, scale, seed, {}};
}
Texture Texture::checker(double base, double contrast, double scale) {
  return Texture{Kind::checker, base, contrast, scale, 1, {}};
}
Texture Texture::stripes(double base, double contrast, double scale, std::uint64_t seed) {
  return Texture{Kind::stripes, base, contrast, scale, seed, {}};
}
Texture Texture::bricks(double base, double contrast, double scale, std::uint64_t seed) {
  return Texture{Kind::bricks, base, contrast, scale, seed, {}};
}

Texture Texture::from_image(const std::string& file, double scale) {
  cv::Mat grey = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (grey.empty()) throw InputError::at(file, 0, "cannot read texture image");
  auto img = std::make_shared<cv::Mat>();
  grey.convertTo(*img, CV_32F, 1.0 / 255.0);
  return Texture{Kind::image, 0.5, 0.5, scale, 1, img};
}

}  // namespace thinobs::synth
