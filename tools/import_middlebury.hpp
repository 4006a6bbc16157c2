#pragma once
// Turns a Middlebury stereo pair (left, right, ground-truth disparity PNG)
// into a one-frame sequence by DATA.md, so that `thinobs eval` scores it.
#include <filesystem>
#include <string>

namespace thinobs {

struct MiddleburyImport {
  std::filesystem::path left, right, gt_disparity;
  double focal_px = 3740;  // nominal full-size Middlebury 2005/2006 values
  double baseline_m = 0.16;
};

// Finds *L.* / *R.* / *GT.png (e.g. aloeL.jpg, aloeR.jpg, aloeGT.png) in dir.
MiddleburyImport find_middlebury(const std::filesystem::path& dir);
void import_middlebury(const MiddleburyImport& in, const std::filesystem::path& out);

}  // namespace thinobs
