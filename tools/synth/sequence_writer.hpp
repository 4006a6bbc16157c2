#pragma once
// `thinobs synth`: renders a whole sequence by DATA.md with its ground truth,
// and the project's standard set of sequences.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tools/synth/render.hpp"
#include "tools/synth/scenes.hpp"
#include "tools/synth/sensors.hpp"

namespace thinobs::synth {

struct SynthOptions {
  std::string scene = "cable";
  std::uint64_t seed = 1;
  int width = 640, height = 480;
  int frames = 0;  // 0: the scene's own count
  SceneVariant variant;
  RenderOptions render;
  bool imu_noise = true;
  double noise_sigma = 1.5;    // grey levels of sensor read noise (plus shot noise)
  double right_gain = 1.03;    // the right camera is a little brighter
};

using Progress = std::function<void(int done, int total)>;

// Writes the sequence into `out` (created). Returns the number of frames.
int write_sequence(const SynthOptions& options, const std::filesystem::path& out, const Progress& progress = {});

struct StandardEntry {
  std::string name;
  SynthOptions options;
};
// The standard set: every scene kind, 12+ sequences, two at 1280x720.
std::vector<StandardEntry> standard_set();

// Ground truth of one left view (exposed for tests).
struct FrameTruth {
  GroundTruthFrame row;
  cv::Mat1f disparity;  // 0 = unknown
  cv::Mat1b obstacle;   // 255 = at least a quarter covered by a thin obstacle
};
FrameTruth frame_truth(const ViewRender& left, const Scene& scene, const CameraRig& rig,
                       const Eigen::Isometry3d& T_world_cam, const Volume& volume, Timestamp t);

// The grey image a camera would give: gain, read and shot noise, 8 bits.
cv::Mat1b expose(const cv::Mat1f& radiance, double gain, double noise_sigma, std::uint64_t seed);

}  // namespace thinobs::synth
