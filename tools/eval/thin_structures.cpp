#include "tools/eval/thin_structures.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace thinobs::eval {

cv::Mat1b thin_structure_mask(const cv::Mat1f& disparity, const ThinStructureRule& rule) {
  constexpr float kUnknownForMin = 1e30f;
  const cv::Mat1b known = (disparity > 0) & (disparity < kUnknownForMin);  // false for NaN and inf too
  const int size = std::max(1, static_cast<int>(std::lround(rule.max_width_px)));
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size));
  // Erosion with the unknown pixels neutral (large), then dilation with them neutral (0).
  cv::Mat1f d = disparity.clone(), eroded, opened;
  d.setTo(kUnknownForMin, ~known);
  cv::erode(d, eroded, disc, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  eroded.setTo(0, eroded >= kUnknownForMin);
  cv::dilate(eroded, opened, disc, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::Mat1b mask(disparity.size(), uchar(0));
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const float v = disparity(y, x);
      if (known(y, x) && v - opened(y, x) >= std::max(rule.min_step_px, rule.min_step_share * v)) mask(y, x) = 255;
    }
  cv::Mat1i labels, stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      if (mask(y, x) && stats(labels(y, x), cv::CC_STAT_AREA) < rule.min_pixels) mask(y, x) = 0;
  (void)n;
  return mask;
}

}  // namespace thinobs::eval
