#pragma once
// `thinobs synth`: its options and what it does with them.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace thinobs::cli {

struct SynthArgs {
  std::string scene = "cable", out, size = "640x480", set, contrast;
  std::vector<std::string> photos, photo_dirs, stops, turns, reverses;
  std::uint64_t seed = 1;
  int frames = 0, jpeg = 0, gt_every = 1;
  bool list = false, blur = false, no_imu_noise = false, lamps = false, jitter = false;
  double speed = 0, thickness = 0, albedo = -1, height_offset = 1e9;
  double gamma = 1, vignetting = 0, lens_blur = 0, read_noise = 1.5, mean_grey = 110, exposure_ms = 12;
};

// Adds the sub-command and its options to `app`, bound to `args`.
CLI::App* add_synth_command(CLI::App& app, SynthArgs& args);
int synth_command(const SynthArgs& args);

}  // namespace thinobs::cli
