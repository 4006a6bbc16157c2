#include "host/io/sequence.hpp"

#include <map>
#include <opencv2/imgcodecs.hpp>

#include "host/io/calibration.hpp"
#include "host/io/csv.hpp"
#include "host/io/sensor_yaml.hpp"

namespace thinobs {
namespace fs = std::filesystem;

Sequence Sequence::open(const fs::path& dir, Reporter report, const fs::path& calibration) {
  Sequence s;
  s.dir_ = dir;
  s.report_ = std::move(report);
  const fs::path mav = dir / "mav0";
  if (!fs::is_directory(mav)) throw InputError::at(dir, 0, "not a sequence: no mav0/ folder");

  const fs::path cam0 = mav / "cam0", cam1 = mav / "cam1";
  if (calibration.empty()) s.left_camera_ = yaml::read_camera(cam0 / "sensor.yaml");
  auto left_list = csv::read_image_list(cam0 / "data.csv", [&](Severity, const std::string& m) {
    ++s.dropped_rows_;
    s.report_.warning(m);
  });
  if (fs::exists(cam1) && calibration.empty()) s.right_camera_ = yaml::read_camera(cam1 / "sensor.yaml");
  const fs::path imu = mav / "imu0";
  if (fs::exists(imu / "data.csv")) s.imu_sensor_ = fs::exists(imu / "sensor.yaml") ? yaml::read_imu(imu / "sensor.yaml") : ImuSensor{};
  if (!calibration.empty()) {
    // Its cameras placed in the body frame by the IMU's mounting, or by where
    // cam0's sensor.yaml (if any) puts the left camera.
    const Eigen::Isometry3d T_B_left =
        fs::exists(cam0 / "sensor.yaml") ? yaml::read_camera(cam0 / "sensor.yaml").T_BS : Eigen::Isometry3d::Identity();
    const StereoCalibration c = in_body_frame(read_calibration(calibration),
                                              s.imu_sensor_ ? s.imu_sensor_->T_BS : Eigen::Isometry3d::Identity(), T_B_left);
    s.left_camera_ = c.left;
    if (fs::exists(cam1)) {
      if (!c.right) throw InputError::at(calibration, 0, "has no second camera for the sequence's cam1");
      s.right_camera_ = c.right;
    }
  }

  std::map<Timestamp, csv::ImageEntry> right_by_time;
  if (s.right_camera_)
    for (auto& e : csv::read_image_list(cam1 / "data.csv", s.report_)) right_by_time[e.t] = e;
  for (const auto& e : left_list) {
    FrameFiles f{e.t, cam0 / "data" / e.filename, {}, e.line, 0};
    if (s.right_camera_) {
      const auto it = right_by_time.find(e.t);
      if (it == right_by_time.end()) {
        s.report_.warning((cam0 / "data.csv").string() + ":" + std::to_string(e.line) + ": frame " + std::to_string(e.t) +
                  " has no cam1 image with the same timestamp; frame skipped");
        ++s.dropped_rows_;
        continue;
      }
      f.right = cam1 / "data" / it->second.filename;
      f.right_line = it->second.line;
    }
    s.frames_.push_back(f);
  }
  if (s.frames_.empty()) throw InputError::at(cam0 / "data.csv", 0, "lists no frame" + std::string(s.dropped_rows_ ? " that can be read" : ""));
  try {
    s.rectifier_ = std::make_shared<Rectifier>(s.left_camera_, s.right_camera_);
  } catch (const std::invalid_argument& e) {
    throw InputError::at(calibration.empty() ? cam1 / "sensor.yaml" : calibration, 0, e.what());
  }

  if (fs::exists(imu / "data.csv")) s.imu_ = csv::read_imu(imu / "data.csv", s.report_);
  if (fs::exists(mav / "odom0" / "data.csv")) s.odometry_ = csv::read_poses(mav / "odom0" / "data.csv", s.report_);
  const fs::path sonar = mav / "sonar0";
  if (fs::exists(sonar / "data.csv")) {
    s.sonar_ring_ = yaml::read_sonar(sonar / "sensor.yaml");
    s.sonar_ = csv::read_sonar(sonar / "data.csv", s.sonar_ring_->count(), s.report_);
  }
  const fs::path gt_state = mav / "state_groundtruth_estimate0" / "data.csv";
  if (fs::exists(gt_state)) s.ground_truth_ = csv::read_ground_truth(gt_state, s.report_);

  const fs::path gt = dir / "gt";
  if (fs::exists(gt / "volume.yaml")) s.volume_ = yaml::read_volume(gt / "volume.yaml");
  if (fs::exists(gt / "frames.csv")) s.gt_frames_ = csv::read_gt_frames(gt / "frames.csv", s.report_);
  return s;
}

std::optional<cv::Mat> Sequence::read_grey(const fs::path& file, std::size_t i, int line) const {
  const std::string where = file.string() + " (frame " + std::to_string(i) + ", " +
                            (file.parent_path().parent_path() / "data.csv").string() + ":" + std::to_string(line) + ")";
  std::error_code error;
  if (!fs::exists(file, error)) {
    report_.warning(where + ": image is " + (error ? "unreadable (" + error.message() + ")" : std::string("missing")) +
            "; frame skipped");
    return std::nullopt;
  }
  cv::Mat grey = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) {
    report_.warning(where + ": image cannot be decoded; frame skipped");
    return std::nullopt;
  }
  const auto& g = geometry();
  if (grey.cols != g.width || grey.rows != g.height) {
    report_.warning(where + ": image is " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) + ", sensor.yaml says " +
            std::to_string(g.width) + "x" + std::to_string(g.height) + "; frame skipped");
    return std::nullopt;
  }
  return grey;
}

std::optional<StereoFrame> Sequence::load(std::size_t i) const {
  const FrameFiles& f = frames_.at(i);
  StereoFrame frame;
  frame.index = i;
  frame.t = f.t;
  const auto left = read_grey(f.left, i, f.left_line);
  if (!left) return std::nullopt;
  frame.left = rectifier_->left(*left);
  if (stereo()) {
    const auto right = read_grey(f.right, i, f.right_line);
    if (!right) return std::nullopt;
    frame.right = rectifier_->right(*right);
  }
  return frame;
}

fs::path Sequence::gt_disparity_file(Timestamp t) const {
  return dir_ / "gt" / "disparity" / (std::to_string(t) + ".pfm");
}
fs::path Sequence::gt_obstacle_file(Timestamp t) const {
  return dir_ / "gt" / "obstacle" / (std::to_string(t) + ".png");
}

}  // namespace thinobs
