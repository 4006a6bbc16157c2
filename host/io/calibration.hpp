#pragma once
// Stereo (or single-camera) calibration files other than EuRoC's sensor.yaml:
//  - Kalibr camchain YAML (cam0, cam1: camera_model pinhole, distortion_model
//    radtan or equidistant, intrinsics, distortion_coeffs, resolution,
//    T_cam_imu and/or T_cn_cnm1);
//  - OpenCV FileStorage stereo calibration (K1 D1 K2 D2 R T, image_width,
//    image_height; optional distortion_model: radtan or equidistant), as
//    cv::stereoCalibrate's results are written;
//  - a EuRoC folder (mav0/ of a sequence) with cam0/ and cam1/ sensor.yaml.
// Every error names the file (and the line, for Kalibr's YAML).
#include <filesystem>
#include <optional>

#include "host/types.hpp"

namespace thinobs {

struct StereoCalibration {
  // What the cameras' T_BS are relative to: the IMU (Kalibr's T_cam_imu), the
  // left camera where the file knows no IMU (its T_BS the identity), or the
  // body frame itself (EuRoC's sensor.yaml).
  enum class Reference { imu, left_camera, body };
  PinholeCamera left;
  std::optional<PinholeCamera> right;
  Reference reference = Reference::left_camera;
};

// Reads any of them (a folder: EuRoC's; OpenCV's by its %YAML:1.0 header or its K1 key; Kalibr's by cam0).
StereoCalibration read_calibration(const std::filesystem::path& file);

// The cameras with T_BS in the body frame: T_B_imu (the IMU's mounting) for
// an IMU-referenced calibration, T_B_left (where the left camera sits) for the other.
StereoCalibration in_body_frame(StereoCalibration calibration, const Eigen::Isometry3d& T_B_imu,
                                const Eigen::Isometry3d& T_B_left);

}  // namespace thinobs
