#include "host/pipeline/vision_check.hpp"

#include <cstdlib>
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
  const long samples = static_cast<long>((image.rows + 3) / 4) * ((image.cols + 3) / 4);
  const double allowed = (1 - p.clipped_share) * samples;  // neither black nor white, at most
  long dark = 0, bright = 0, seen = 0;
  for (int y = 0; y < image.rows; y += 4) {
    const uchar* row = image.ptr<uchar>(y);
    for (int x = 0; x < image.cols; x += 4, ++seen) {
      dark += row[x] <= p.dark_level;
      bright += row[x] >= p.bright_level;
    }
    // A scene shows itself within a few rows: stop as soon as neither can be reached.
    if (seen - dark > allowed && seen - bright > allowed) return Blindness::none;
  }
  if (samples == 0) return Blindness::none;
  if (dark >= p.clipped_share * samples) return Blindness::dark;
  if (bright >= p.clipped_share * samples) return Blindness::saturated;
  return Blindness::none;
}

bool same_image(const cv::Mat1b& image, const cv::Mat1b& previous, const VisionCheckParams& p) {
  if (image.size() != previous.size() || image.empty()) return false;
  // Every 4th row tells a repeated image from a new one, and a new one (the
  // sensor's noise alone) shows within its first rows.
  const double limit = p.frozen_mean_diff * ((image.rows + 3) / 4) * static_cast<double>(image.cols);
  long difference = 0;
  for (int y = 0; y < image.rows; y += 4) {
    const uchar* a = image.ptr<uchar>(y);
    const uchar* b = previous.ptr<uchar>(y);
    for (int x = 0; x < image.cols; ++x) difference += std::abs(int(a[x]) - int(b[x]));
    if (difference >= limit) return false;
  }
  return true;
}

}  // namespace thinobs
