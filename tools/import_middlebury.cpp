#include "tools/import_middlebury.hpp"

#include <opencv2/imgcodecs.hpp>

#include "host/error.hpp"
#include "host/io/csv.hpp"
#include "host/io/pfm.hpp"
#include "host/io/sensor_yaml.hpp"

namespace thinobs {
namespace fs = std::filesystem;

MiddleburyImport find_middlebury(const fs::path& dir) {
  MiddleburyImport m;
  if (!fs::is_directory(dir)) throw InputError::at(dir, 0, "not a folder");
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string stem = e.path().stem().string();
    if (stem.size() >= 2 && stem.compare(stem.size() - 2, 2, "GT") == 0) m.gt_disparity = e.path();
    else if (!stem.empty() && stem.back() == 'L') m.left = e.path();
    else if (!stem.empty() && stem.back() == 'R') m.right = e.path();
  }
  if (m.left.empty() || m.right.empty() || m.gt_disparity.empty())
    throw InputError::at(dir, 0, "expected *L.*, *R.* and *GT.png (left, right, ground-truth disparity)");
  return m;
}

void import_middlebury(const MiddleburyImport& in, const fs::path& out) {
  const cv::Mat left = cv::imread(in.left.string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread(in.right.string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat gt = cv::imread(in.gt_disparity.string(), cv::IMREAD_GRAYSCALE);
  if (left.empty()) throw InputError::at(in.left, 0, "cannot read image");
  if (right.empty()) throw InputError::at(in.right, 0, "cannot read image");
  if (gt.empty()) throw InputError::at(in.gt_disparity, 0, "cannot read ground truth");
  if (left.size() != right.size() || left.size() != gt.size())
    throw InputError::at(in.gt_disparity, 0, "left, right and ground truth differ in size");

  const Timestamp t = 1'000'000'000;
  const std::string name = std::to_string(t) + ".png";
  for (int c = 0; c < 2; ++c) {
    const fs::path cam = out / "mav0" / (c == 0 ? "cam0" : "cam1");
    fs::create_directories(cam / "data");
    PinholeCamera pc;
    pc.width = left.cols, pc.height = left.rows;
    pc.fu = pc.fv = in.focal_px;
    pc.cu = (left.cols - 1) / 2.0, pc.cv = (left.rows - 1) / 2.0;
    pc.rate_hz = 1;
    pc.T_BS.translation().x() = c == 0 ? 0.0 : in.baseline_m;
    yaml::write_camera(cam / "sensor.yaml", pc, "Middlebury pair (rectified)");
    cv::imwrite((cam / "data" / name).string(), c == 0 ? left : right);
    csv::Writer list(cam / "data.csv", "#timestamp [ns],filename");
    list << std::to_string(t) + "," + name;
  }
  fs::create_directories(out / "gt" / "disparity");
  fs::create_directories(out / "gt" / "obstacle");
  cv::Mat1f disparity;
  gt.convertTo(disparity, CV_32F);  // value = disparity in pixels, 0 = unknown
  pfm::write(out / "gt" / "disparity" / (std::to_string(t) + ".pfm"), disparity);
  cv::imwrite((out / "gt" / "obstacle" / name).string(), cv::Mat1b(gt.size(), uchar(0)));  // no obstacle mask
  yaml::write_volume(out / "gt" / "volume.yaml", ground_robot_volume());
}

}  // namespace thinobs
