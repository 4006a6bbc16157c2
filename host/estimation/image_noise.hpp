#pragma once
// The sensor noise of a frame, and the gradient that noise alone reaches:
// the floor under the thin-structure boost (EdgeParams::boost_floor). Noise
// has crossings with an opposite one close by everywhere; without the floor,
// at the low thresholds of a bare wall or a dim scene, the boost raised them
// into edges, matched at random in the other view.
#include <opencv2/core.hpp>
#include <vector>

#include "stages/stages.hpp"

namespace thinobs {

// Standard deviation of the image's noise [grey levels], from the response
// to the 3x3 mask [1 -2 1; -2 4 -2; 1 -2 1] (zero on any plane, so on
// smooth shading; 6 sigma on white noise). A low quantile of its magnitude,
// not the mean, so that the texture and edges of the image count little.
// `histogram` is reused from frame to frame.
double image_noise_sigma(const cv::Mat1b& image, std::vector<int>& histogram);

// Standard deviation of one gradient component [grey levels / px] of the
// edges stage (the central difference of the finer blur, plan.taps0) on
// white noise of `image_sigma`.
double gradient_noise_sigma(double image_sigma, const EdgePlan& plan);

}  // namespace thinobs
