#pragma once
// Surface albedo for the renderer: procedural patterns, or any image file,
// evaluated at a surface point's 2-D coordinates in metres.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace thinobs::synth {

struct Texture {
  enum class Kind { uniform, noise, checker, stripes, bricks, image };
  Kind kind = Kind::uniform;
  double base = 0.5;      // mean albedo, 0..1
  double contrast = 0.0;  // pattern amplitude around the base
  double scale = 0.1;     // metres per pattern cell
  std::uint64_t seed = 1;
  std::shared_ptr<const cv::Mat> image;  // CV_32F grey 0..1, for Kind::image

  double albedo(const Eigen::Vector2d& uv) const;
  double mean_albedo() const;  // over the pattern (for an image: its mean grey)

  static Texture uniform(double base);
  static Texture noise(double base, double contrast, double scale, std::uint64_t seed);
  static Texture checker(double base, double contrast, double scale);
  static Texture stripes(double base, double contrast, double scale, std::uint64_t seed);
  static Texture bricks(double base, double contrast, double scale, std::uint64_t seed);
  // Tiles an image file over the surface, `scale` metres per image width. Throws InputError.
  static Texture from_image(const std::string& file, double scale);
};

// Smooth value noise in [-1, 1] (fractal sum of 4 octaves); deterministic for a seed.
double fractal_noise(double x, double y, std::uint64_t seed);
// A uniform number in [0, 1) from integers: counter-based, so results do not depend on threads.
double hash01(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0);

}  // namespace thinobs::synth
