#pragma once
// Reference stage 1, edges: what the stage means, written to be read.
#include "stages/stages.hpp"

namespace thinobs::ref {

// Separable Gaussian blur with replicated borders, in 1/16 grey levels
// (EdgePlan::kBlurBits), rounded half up.
cv::Mat1w blur(const cv::Mat1b& grey, const std::vector<int>& taps);

// DoG zero crossings of the two blurs, gradient of the finer one, thresholds
// and hysteresis linking.
void edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out);

}  // namespace thinobs::ref
