#pragma once
// Rectification of a stereo pair (or undistortion of a single camera) from
// its calibration: OpenCV's stereoRectify for radial-tangential lenses, its
// fisheye model for equidistant ones. The maps are built once; an already
// rectified pair passes through untouched, bit for bit.
#include <opencv2/core.hpp>
#include <optional>

#include "host/types.hpp"

namespace thinobs {

class Rectifier {
 public:
  // right == nullopt: monocular, the left view is only undistorted.
  Rectifier(const PinholeCamera& left, const std::optional<PinholeCamera>& right);

  const RectifiedGeometry& geometry() const { return geometry_; }
  bool pass_through() const { return pass_through_; }

  cv::Mat left(const cv::Mat& grey) const { return apply(grey, map_left_x_, map_left_y_); }
  cv::Mat right(const cv::Mat& grey) const { return apply(grey, map_right_x_, map_right_y_); }

  // True when a pair needs no rectification: zero distortion, equal intrinsics,
  // identity relative rotation and a baseline along x.
  static bool already_rectified(const PinholeCamera& left, const PinholeCamera& right);

 private:
  cv::Mat apply(const cv::Mat& grey, const cv::Mat& map_x, const cv::Mat& map_y) const;

  RectifiedGeometry geometry_;
  bool pass_through_ = false;
  cv::Mat map_left_x_, map_left_y_, map_right_x_, map_right_y_;
};

}  // namespace thinobs
