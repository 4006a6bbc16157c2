#pragma once
// The YAML files of the data contract: EuRoC camera and IMU sensor.yaml,
// sonar0/sensor.yaml and gt/volume.yaml. Readers throw InputError naming
// file:line; writers produce what the readers (and EuRoC tools) accept.
#include <filesystem>
#include <string>

#include "host/report.hpp"
#include "host/types.hpp"

namespace thinobs::yaml {

PinholeCamera read_camera(const std::filesystem::path& file);

// Checks shared with the other calibration readers (host/io/calibration.hpp),
// each error naming file:line: a 4x4 rigid transform (rotation, last row
// 0 0 0 1) and a camera's intrinsics (positive focal lengths, the principal
// point inside the image).
Eigen::Isometry3d rigid_transform(const Eigen::Matrix4d& m, const std::filesystem::path& file, int line,
                                  const std::string& name);
// `what` ("K2", "cam1") starts each message where the file has several cameras.
void check_intrinsics(const PinholeCamera& camera, const std::filesystem::path& file, int line, const std::string& what = {});
ImuSensor read_imu(const std::filesystem::path& file);
SonarRing read_sonar(const std::filesystem::path& file);
Volume read_volume(const std::filesystem::path& file);

void write_camera(const std::filesystem::path& file, const PinholeCamera& camera, const std::string& comment);
void write_imu(const std::filesystem::path& file, const ImuSensor& imu);
void write_sonar(const std::filesystem::path& file, const SonarRing& ring);
void write_volume(const std::filesystem::path& file, const Volume& volume);

}  // namespace thinobs::yaml
