#pragma once
// `thinobs sgbm`: the paper's baseline, OpenCV's StereoSGBM, writing a results
// folder by DATA.md so that the evaluator scores it like any other method.
#include <filesystem>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <optional>

#include "host/io/sequence.hpp"

namespace thinobs::baseline {

struct SgbmOptions {
  bool three_way = false;            // MODE_SGBM_3WAY instead of the paper's MODE_SGBM
  double min_obstacle_share = 1e-3;  // vision alarm when this share of the image is obstacle
  bool overlay = false;
  std::optional<Volume> volume;      // overrides gt/volume.yaml
};

// Block 5, P1 = 8*5^2, P2 = 32*5^2, uniqueness 10, speckle filter (window 100,
// range 2), 64 disparities at 640 wide and in proportion (128 at 1280).
cv::Ptr<cv::StereoSGBM> make_sgbm(int width, bool three_way);
// Disparity in pixels, NaN where SGBM gives none.
cv::Mat1f sgbm_disparity(cv::StereoSGBM& sgbm, const cv::Mat& left, const cv::Mat& right);

// The pixels whose 3-D point (from their disparity) lies in S: 255, else 0.
cv::Mat1b label_volume(const cv::Mat1f& disparity, const RectifiedGeometry& g, const Volume& volume,
                       double* nearest_m);

// Runs over the whole sequence; returns the number of frames written.
int run_sgbm(const Sequence& seq, const std::filesystem::path& out, const SgbmOptions& options,
             const std::function<void(int, int)>& progress = {});

}  // namespace thinobs::baseline
