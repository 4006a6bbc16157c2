#pragma once
// Thin structures in a dense ground-truth disparity map, for scoring real
// stereo pairs (Middlebury 2014, KITTI, ETH3D) the way the generated
// sequences are scored: rods, cables, branches, poles narrower than
// max_width_px that stand out in front of what lies behind them.
#include <opencv2/core.hpp>

namespace thinobs::eval {

struct ThinStructureRule {
  double max_width_px = 13;     // no disc this wide fits inside a thin structure
  double min_step_px = 2;       // it stands out from what a disc fits by at least this ...
  double min_step_share = 0.1;  // ... and by this share of its disparity
  int min_pixels = 20;          // smaller pieces (the tips of a large object's corners) are left out
};

// 255 where a pixel belongs to a thin structure: the disparity's opening
// with a disc of max_width_px (the nearest surface that such a disc fits
// into, as a height map) lies behind the pixel by the rule's step. Unknown
// disparities (0, inf, NaN) are left out of both the erosion and the dilation.
cv::Mat1b thin_structure_mask(const cv::Mat1f& disparity, const ThinStructureRule& rule = {});

}  // namespace thinobs::eval
