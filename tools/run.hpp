#pragma once
// `thinobs run`: the detector over a whole sequence, writing a results folder
// by DATA.md (frames.csv, disparity and sigma PFMs, obstacle masks, overlays,
// summary.json with per-stage milliseconds).
#include <filesystem>
#include <functional>

#include "host/io/sequence.hpp"
#include "host/pipeline/detector.hpp"
#include "tools/console.hpp"

namespace thinobs::cli {

struct RunOptions {
  DetectorConfig config;
  bool volume_from_config = false;  // else the sequence's gt/volume.yaml when it has one
  bool overlay = false;
  Reporter report = stderr_reporter();  // blind stretches of frames
};

// Returns the number of frames written.
int run_detector(const Sequence& seq, const std::filesystem::path& out, RunOptions options,
                 const std::function<void(int, int)>& progress = {});

}  // namespace thinobs::cli
