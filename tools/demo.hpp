#pragma once
#include <filesystem>

namespace thinobs::cli {
// `thinobs demo`: renders a short scene, runs the detector and the SGBM
// baseline on it, scores both and writes overlays and plots into `out`.
// Returns the exit code.
int run_demo(const std::filesystem::path& out);
}  // namespace thinobs::cli
