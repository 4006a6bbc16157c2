#pragma once
// Turns a Middlebury stereo pair into a one-frame sequence by DATA.md, so
// that `thinobs run`, `thinobs sgbm` and `thinobs eval` take it like any
// other. Two layouts:
//  - 2005/2006: *L.*, *R.* and *GT.png (disparity in pixels, 0 unknown);
//    focal length and baseline from the options;
//  - 2014 (MiddEval3): im0.png, im1.png, disp0GT.pfm, calib.txt and
//    optionally mask0nocc.png (0 = no ground truth).
// Both cameras get the same principal point (the image centre), so that the disparities
// are the ground truth's (metric depths are then off by calib.txt's doffs).
// gt/obstacle marks the pair's thin structures (tools/eval/thin_structures.hpp),
// so that completeness and obstacle depth accuracy score them.
#include <filesystem>
#include <string>

namespace thinobs {

struct MiddleburyImport {
  std::filesystem::path left, right, gt_disparity;
  std::filesystem::path calib, valid_mask;  // 2014 only (the mask may be absent)
  double focal_px = 3740;  // 2005/2006: nominal full-size values
  double baseline_m = 0.16;
};

// Finds either layout in dir; a 2014 pair's focal length and baseline come from its calib.txt.
MiddleburyImport find_middlebury(const std::filesystem::path& dir);
void import_middlebury(const MiddleburyImport& in, const std::filesystem::path& out);

}  // namespace thinobs
