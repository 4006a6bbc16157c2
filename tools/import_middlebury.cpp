#include "tools/import_middlebury.hpp"

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "host/io/csv.hpp"
#include "host/io/sensor_yaml.hpp"
#include "host/report.hpp"
#include "tools/eval/thin_structures.hpp"
#include "tools/io/pfm.hpp"

namespace thinobs {
namespace fs = std::filesystem;

namespace {

struct Calibration {
  double fx = 0, cx = 0, cy = 0, baseline_mm = 0;
};

// calib.txt: "cam0=[f 0 cx; 0 f cy; 0 0 1]", "baseline=237.6", ... one a line.
Calibration read_calib(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError::at(file, 0, "cannot open");
  Calibration c;
  bool cam0 = false, baseline = false;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t\r") + 1);
    for (char& ch : value)
      if (ch == '[' || ch == ']' || ch == ';') ch = ' ';
    std::istringstream v(value);
    if (key == "cam0") {
      double m[9];
      for (double& x : m)
        if (!(v >> x)) throw InputError::at(file, n, "cam0 needs 9 numbers");
      c.fx = m[0], c.cx = m[2], c.cy = m[5];
      cam0 = true;
    } else if (key == "baseline") {
      if (!(v >> c.baseline_mm) || !(c.baseline_mm > 0)) throw InputError::at(file, n, "baseline must be a positive number [mm]");
      baseline = true;
    }
  }
  if (!cam0 || !(c.fx > 0)) throw InputError::at(file, 0, "no cam0 matrix with a positive focal length");
  if (!baseline) throw InputError::at(file, 0, "no baseline");
  return c;
}

}  // namespace

MiddleburyImport find_middlebury(const fs::path& dir) {
  MiddleburyImport m;
  if (!fs::is_directory(dir)) throw InputError::at(dir, 0, "not a folder");
  if (fs::exists(dir / "calib.txt")) {
    m.left = dir / "im0.png", m.right = dir / "im1.png", m.gt_disparity = dir / "disp0GT.pfm", m.calib = dir / "calib.txt";
    for (const fs::path& p : {m.left, m.right, m.gt_disparity})
      if (!fs::exists(p)) throw InputError::at(p, 0, "missing (a Middlebury 2014 pair has im0.png, im1.png, disp0GT.pfm)");
    if (fs::exists(dir / "mask0nocc.png")) m.valid_mask = dir / "mask0nocc.png";
    const Calibration c = read_calib(m.calib);
    m.focal_px = c.fx;
    m.baseline_m = c.baseline_mm / 1000.0;
    return m;
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string stem = e.path().stem().string();
    if (stem.size() >= 2 && stem.compare(stem.size() - 2, 2, "GT") == 0) m.gt_disparity = e.path();
    else if (!stem.empty() && stem.back() == 'L') m.left = e.path();
    else if (!stem.empty() && stem.back() == 'R') m.right = e.path();
  }
  if (m.left.empty() || m.right.empty() || m.gt_disparity.empty())
    throw InputError::at(dir, 0,
                         "expected *L.*, *R.* and *GT.png (Middlebury 2005/2006) or calib.txt, im0.png, im1.png and "
                         "disp0GT.pfm (Middlebury 2014)");
  return m;
}

void import_middlebury(const MiddleburyImport& in, const fs::path& out) {
  const cv::Mat left = cv::imread(in.left.string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread(in.right.string(), cv::IMREAD_GRAYSCALE);
  if (left.empty()) throw InputError::at(in.left, 0, "cannot read image");
  if (right.empty()) throw InputError::at(in.right, 0, "cannot read image");
  cv::Mat1f disparity;  // pixels, 0 = unknown
  if (in.gt_disparity.extension() == ".pfm") {
    const cv::Mat gt = pfm::read(in.gt_disparity);
    if (gt.channels() != 1) throw InputError::at(in.gt_disparity, 0, "expected a one-channel disparity PFM");
    disparity = gt;
    for (float& d : disparity)
      if (!std::isfinite(d) || d < 0) d = 0;
  } else {
    const cv::Mat gt = cv::imread(in.gt_disparity.string(), cv::IMREAD_GRAYSCALE);
    if (gt.empty()) throw InputError::at(in.gt_disparity, 0, "cannot read ground truth");
    gt.convertTo(disparity, CV_32F);  // value = disparity in pixels, 0 = unknown
  }
  if (left.size() != right.size() || left.size() != disparity.size())
    throw InputError::at(in.gt_disparity, 0, "left, right and ground truth differ in size");
  if (!in.valid_mask.empty()) {
    const cv::Mat valid = cv::imread(in.valid_mask.string(), cv::IMREAD_GRAYSCALE);
    if (valid.size() != disparity.size()) throw InputError::at(in.valid_mask, 0, "differs in size from the images");
    disparity.setTo(0, valid == 0);
  }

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
  pfm::write(out / "gt" / "disparity" / (std::to_string(t) + ".pfm"), disparity);
  cv::imwrite((out / "gt" / "obstacle" / name).string(), eval::thin_structure_mask(disparity));
  yaml::write_volume(out / "gt" / "volume.yaml", ground_robot_volume());
}

}  // namespace thinobs
