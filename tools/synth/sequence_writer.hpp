#pragma once
// `thinobs synth`: renders a whole sequence by DATA.md with its ground truth,
// and the project's standard set of sequences.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tools/synth/imaging.hpp"
#include "tools/synth/render.hpp"
#include "tools/synth/scenes.hpp"
#include "tools/synth/sensors.hpp"

namespace thinobs::synth {

struct SynthOptions {
  std::string scene = "cable";
  std::uint64_t seed = 1;
  int width = 640, height = 480;
  int frames = 0;  // 0: the scene's own count
  // gt/disparity and gt/obstacle at every gt_every-th frame (gt/frames.csv at
  // all): a long sequence scored at sampled frames, as real datasets are.
  int gt_every = 1;
  SceneVariant variant;
  RenderOptions render;
  Imaging imaging;
  bool imu_noise = true;
};

using Progress = std::function<void(int done, int total)>;

// Writes the sequence into `out` (created). Returns the number of frames.
int write_sequence(const SynthOptions& options, const std::filesystem::path& out, const Progress& progress = {});

struct SetEntry {
  std::string name;
  SynthOptions options;
};
// The standard set: every scene kind, 12+ sequences, two at 1280x720. Every
// default is tuned on it.
std::vector<SetEntry> standard_set();
// The validation set: other seeds, and images formed otherwise (real
// photographs as textures, response curves, vignetting, lens blur, noise,
// JPEG, jittered anti-aliasing, lamps, longer exposures), obstacles of other
// colours and diameters, horizontal cables near the camera's height, stops,
// turns on the spot and reversing. Nothing is tuned on it. Its photographs
// are looked up by name in `photo_dirs` (the first that has each); a missing
// one throws InputError naming it.
std::vector<SetEntry> validation_set(const std::vector<std::filesystem::path>& photo_dirs);
// Where validation_set looks by default: Debian's opencv-doc images and the
// repository's EuRoC frames (relative to the repository's root).
std::vector<std::filesystem::path> default_photo_dirs();

// Ground truth of one left view (exposed for tests).
struct FrameTruth {
  GroundTruthFrame row;
  cv::Mat1f disparity;  // 0 = unknown
  cv::Mat1b obstacle;   // 255 = at least a quarter covered by a thin obstacle
};
FrameTruth frame_truth(const ViewRender& left, const Scene& scene, const CameraRig& rig,
                       const Eigen::Isometry3d& T_world_cam, const Volume& volume, Timestamp t);

}  // namespace thinobs::synth
