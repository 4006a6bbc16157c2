#pragma once
// `thinobs run`: the detector over a whole sequence, writing a results folder
// by docs/DATA.md (frames.csv, summary.json with the configuration and
// per-stage times, and the per-frame files OutputChoice names).
#include <filesystem>
#include <functional>

#include "host/io/sequence.hpp"
#include "host/pipeline/detector.hpp"
#include "tools/console.hpp"
#include "tools/io/results.hpp"

namespace thinobs::cli {

struct RunOptions {
  DetectorConfig config;
  bool volume_from_config = false;  // else the sequence's gt/volume.yaml when it has one
  OutputChoice outputs;  // the per-frame files (default: obstacle masks, edge lists, dense maps at ground-truth frames)
  Reporter report = stderr_reporter();  // blind stretches of frames
};

// Returns the number of frames written.
int run_detector(const Sequence& seq, const std::filesystem::path& out, RunOptions options,
                 const std::function<void(int, int)>& progress = {});

}  // namespace thinobs::cli
