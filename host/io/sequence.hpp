#pragma once
// A sequence by DATA.md: an EuRoC/ASL folder, optionally with odometry,
// sonar and ground truth. Opening reads and checks every calibration and CSV
// (an unreadable or malformed file stops here, before any work; a bad row is
// reported and skipped); images are read per frame, and a missing or
// unreadable one is reported and its frame skipped.
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "host/io/rectify.hpp"
#include "host/report.hpp"
#include "host/types.hpp"

namespace thinobs {

struct StereoFrame {
  std::size_t index = 0;
  Timestamp t = 0;
  cv::Mat left, right;  // rectified 8-bit grey; right empty for mono
};

class Sequence {
 public:
  // calibration: a Kalibr or OpenCV calibration file (host/io/calibration.hpp)
  // that replaces the cameras' sensor.yaml files; empty: those files.
  static Sequence open(const std::filesystem::path& dir, Reporter report = {}, const std::filesystem::path& calibration = {});

  const std::filesystem::path& dir() const { return dir_; }
  std::string name() const { return dir_.filename().string(); }
  bool stereo() const { return right_camera_.has_value(); }
  const RectifiedGeometry& geometry() const { return rectifier_->geometry(); }
  const Rectifier& rectifier() const { return *rectifier_; }
  const PinholeCamera& left_camera() const { return left_camera_; }
  const std::optional<PinholeCamera>& right_camera() const { return right_camera_; }

  std::size_t frame_count() const { return frames_.size(); }
  // Rows of cam0/data.csv that gave no frame (a bad row, no cam1 partner): reported when opened.
  int dropped_rows() const { return dropped_rows_; }
  Timestamp timestamp(std::size_t i) const { return frames_.at(i).t; }
  // The rectified pair of frame i, or nullopt (reported) when an image is missing or unreadable.
  std::optional<StereoFrame> load(std::size_t i) const;

  const std::optional<ImuSensor>& imu_sensor() const { return imu_sensor_; }
  const std::vector<ImuSample>& imu() const { return imu_; }
  const std::vector<PoseSample>& odometry() const { return odometry_; }
  const std::optional<SonarRing>& sonar_ring() const { return sonar_ring_; }
  const std::vector<SonarReading>& sonar() const { return sonar_; }
  const std::vector<GroundTruthState>& ground_truth() const { return ground_truth_; }

  // gt/: volume, per-frame rows, and the per-frame files (which may be absent).
  const std::optional<Volume>& volume() const { return volume_; }
  const std::vector<GroundTruthFrame>& gt_frames() const { return gt_frames_; }
  std::filesystem::path gt_disparity_file(Timestamp t) const;
  std::filesystem::path gt_obstacle_file(Timestamp t) const;

 private:
  struct FrameFiles {
    Timestamp t = 0;
    std::filesystem::path left, right;
    int left_line = 0, right_line = 0;  // lines of cam0/ and cam1/data.csv
  };

  std::optional<cv::Mat> read_grey(const std::filesystem::path& file, std::size_t i, int line) const;

  std::filesystem::path dir_;
  Reporter report_;
  PinholeCamera left_camera_;
  std::optional<PinholeCamera> right_camera_;
  std::shared_ptr<const Rectifier> rectifier_;  // maps are built once and shared by copies
  std::vector<FrameFiles> frames_;
  int dropped_rows_ = 0;
  std::optional<ImuSensor> imu_sensor_;
  std::vector<ImuSample> imu_;
  std::vector<PoseSample> odometry_;
  std::optional<SonarRing> sonar_ring_;
  std::vector<SonarReading> sonar_;
  std::vector<GroundTruthState> ground_truth_;
  std::optional<Volume> volume_;
  std::vector<GroundTruthFrame> gt_frames_;
};

}  // namespace thinobs
