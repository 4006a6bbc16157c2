#pragma once
// Shared test inputs: the data shipped in tests/data, and small generated
// sequences rendered once per build of the tests.
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <unistd.h>
#include <string>

#include "host/estimation/motion_prior.hpp"
#include "host/io/sequence.hpp"
#include "tools/synth/sequence_writer.hpp"

namespace thinobs::test {

inline std::filesystem::path data_dir() { return THINOBS_TEST_DATA; }

// The generator's 640x480 rectified rig: fx = 500, baseline 0.12 m.
inline RectifiedGeometry vga_geometry() { return synth::CameraRig::ground_robot(640, 480).geometry(); }

// A fresh empty folder under the test's temporary directory.
inline std::filesystem::path scratch(const std::string& name) {
  const auto p = std::filesystem::path(THINOBS_TEST_TMPDIR) / ("thinobs_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// A generated sequence, rendered once and kept on disk for every test process
// (ctest runs each test in its own process), under a key of the generator's
// sources (tests/CMakeLists.txt). `key` names the options: callers give each
// setting its own.
inline std::filesystem::path generated(const synth::SynthOptions& o, const std::string& key) {
  namespace fs = std::filesystem;
  const fs::path cache = THINOBS_TEST_SEQUENCES;
  const fs::path dir = cache / key;
  if (fs::exists(dir)) return dir;
  // Render beside, then rename: a process never sees a half-written sequence.
  const fs::path tmp = cache / (key + ".tmp" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  synth::write_sequence(o, tmp);
  std::error_code ec;
  fs::rename(tmp, dir, ec);
  if (ec) fs::remove_all(tmp);  // another process was first; its copy is the same
  return dir;
}

inline std::filesystem::path generated(const std::string& scene, int frames, int width = 320, int height = 240,
                                       std::uint64_t seed = 5, bool imu_noise = true) {
  synth::SynthOptions o;
  o.scene = scene;
  o.seed = seed;
  o.width = width;
  o.height = height;
  o.frames = frames;
  o.imu_noise = imu_noise;
  return generated(o, scene + "_" + std::to_string(frames) + "_" + std::to_string(width) + "x" + std::to_string(height) +
                          "_" + std::to_string(seed) + (imu_noise ? "" : "_ideal"));
}

// Copies a folder tree (for tests that break a copy of a sequence).
inline std::filesystem::path copy_of(const std::filesystem::path& src, const std::string& name) {
  const auto dst = scratch(name);
  std::filesystem::copy(src, dst, std::filesystem::copy_options::recursive);
  return dst;
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// Ground-truth camera motion of a sequence between two frame times (p_new = T p_current).
inline Eigen::Isometry3d truth(const Sequence& s, Timestamp a, Timestamp b) {
  std::vector<PoseSample> gt;
  for (const auto& g : s.ground_truth()) gt.push_back({g.t, g.T_world_body});
  const Eigen::Isometry3d T_w_b0 = *interpolate_pose(gt, a), T_w_b1 = *interpolate_pose(gt, b);
  const Eigen::Isometry3d& T_B_C = s.geometry().T_B_C;
  return T_B_C.inverse() * T_w_b1.inverse() * T_w_b0 * T_B_C;
}

// A prior source holding a sequence's whole logs (all of them fit its history),
// optionally without the odometry or the IMU.
inline MotionPriorSource priors_of(const Sequence& s, bool odometry = true, bool imu = true) {
  MotionPriorSource priors(s.geometry().T_B_C, s.imu_sensor() ? s.imu_sensor()->T_BS : Eigen::Isometry3d::Identity());
  if (odometry)
    for (const PoseSample& p : s.odometry()) priors.add_odometry(p);
  if (imu)
    for (const ImuSample& m : s.imu()) priors.add_imu(m);
  return priors;
}

}  // namespace thinobs::test
