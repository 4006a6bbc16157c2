#pragma once
// What a camera does to the light that reaches it, after the ray caster
// (render.hpp) has integrated the radiance over each pixel: the lens's blur
// and vignetting, the auto-exposure's gain, read and shot noise, the
// response curve, 8 bits, and optionally a JPEG encoder's losses. Every
// effect has its default off (or at the standard set's value), so that the
// standard set stays what it was; the validation set turns them on
// (sequence_writer.cpp) to check that the detector follows the physics of
// cameras rather than one generator's images.
#include <cstdint>
#include <opencv2/core.hpp>

namespace thinobs::synth {

struct Imaging {
  double read_noise = 1.5;   // grey levels (linear, before the response curve)
  double shot_noise = 0.01;  // photon noise: variance per grey level of signal
  double mean_grey = 110;    // auto-exposure, locked on the first frame: the left view's mean, after the response
  double gamma = 1;          // response: out = 255 (in / 255)^(1 / gamma); 1 = linear
  double vignetting = 0;     // relative fall-off of the light at the image's corners (cos^4 law's share)
  double lens_blur_px = 0;   // sigma of a Gaussian point-spread function, 0 = none
  double right_gain = 1.03;  // the right camera's sensitivity relative to the left's
  int jpeg_quality = 0;      // 1-100: the frames pass through a JPEG encoder; 0 = none
};

// The auto-exposure's gain for a view's radiance, so that its mean lands on mean_grey.
double exposure_gain(const cv::Mat1f& radiance, const Imaging& imaging);

// The 8-bit image a camera gives for a view's radiance (grey levels 0..255 of
// a white surface lit head-on at exposure 1), with `gain` applied.
// Counter-based noise: the same seed gives the same image on any thread count.
cv::Mat1b expose(const cv::Mat1f& radiance, double gain, const Imaging& imaging, std::uint64_t seed);

}  // namespace thinobs::synth
