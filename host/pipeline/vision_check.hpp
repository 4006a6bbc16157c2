#pragma once
// Whether a frame's image can support detection at all. A safety sensor's
// worst failure is to run and see nothing without a word: a black, saturated
// or frozen camera, or a view with almost no edges, is flagged per frame
// (FrameResult::blind, frames.csv's vision_ok) so that the robot knows that
// only its sonars watch.
#include <opencv2/core.hpp>

namespace thinobs {

enum class Blindness {
  none,       // the frame supports detection
  dark,       // nearly every pixel black (lens cap, no light)
  saturated,  // nearly every pixel white (sun, overexposure)
  frozen,     // the same image as the last frame while the odometry moved (a stalled driver)
  few_edges,  // fewer edges than VisionCheckParams::min_edges (fog, a bare view)
};
const char* blindness_name(Blindness b);  // "dark", ..., "" for none

struct VisionCheckParams {
  int dark_level = 16;           // grey levels: a pixel at or below is black
  int bright_level = 239;        // and at or above, white
  double clipped_share = 0.98;   // the share of black (white) pixels that makes a frame dark (saturated)
  double frozen_mean_diff = 0.5; // grey levels: mean |difference| to the last image under this is the same image
  int min_edges = 1000;          // per 640x480 frame, scaled with the area; the bare white_wall has 4,000 and more
};

// dark, saturated or none, from the image alone (every 4th pixel of every 4th row).
Blindness clipped_image(const cv::Mat1b& image, const VisionCheckParams& p);

// Whether `image` repeats `previous` (same size, mean |difference| over every 4th row under frozen_mean_diff).
bool same_image(const cv::Mat1b& image, const cv::Mat1b& previous, const VisionCheckParams& p);

}  // namespace thinobs
