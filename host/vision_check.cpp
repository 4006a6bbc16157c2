#include "host/vision_check.hpp"

#include <opencv2/core.hpp>

namespace thinobs {

const char* blindness_name(Blindness b) {
  switch (b) {
    case Blindness::dark: return "dark";
    case Blindness::saturated: return "saturated";
    case Blindness::frozen: return "frozen";
    case Blindness::few_edges: return "few_edges";
    case Blindness::none: break;
  }
  return "";
}

Blindness clipped_image(const cv::Mat1b& image, const VisionCheckParams& p) {
  long dark = 0, bright = 0, total = 0;
  for (int y = 0; y < image.rows; y += 4) {
    const uchar* row = image.ptr<uchar>(y);
    for (int x = 0; x < image.cols; x += 4, ++total) {
      dark += row[x] <= p.dark_level;
      bright += row[x] >= p.bright_level;
    }
  }
  if (total == 0) return Blindness::none;
  if (dark >= p.clipped_share * total) return Blindness::dark;
  if (bright >= p.clipped_share * total) return Blindness::saturated;
  return Blindness::none;
}

bool same_image(const cv::Mat1b& image, const cv::Mat1b& previous, const VisionCheckParams& p) {
  if (image.size() != previous.size() || image.empty()) return false;
  return cv::norm(image, previous, cv::NORM_L1) < p.frozen_mean_diff * static_cast<double>(image.total());
}

}  // namespace thinobs
