#pragma once
// SIMD stage 2, distance: ref/distance.cpp's two phases on xsimd lanes, the
// first (per column) across columns, the second (the window of columns
// within max_px) across a row's pixels, both over the cores. Equal to the
// reference, tie rule included.
#include <vector>

#include "host/stages.hpp"
#include "simd/per_thread.hpp"

namespace thinobs::simd {

// Buffers kept from frame to frame: after the first frame of a size, no allocation.
struct DistanceWorkspace {
  int width = 0, height = 0, radius = -1;
  std::vector<std::int32_t> col_sq, col_row;  // phase 1: per pixel, its column's nearest edge
  std::vector<std::int32_t> above, below;     // phase 1: the running nearest edge row per column
  // Phase 2, per thread: a row of col_sq with max_px of "far" each side, and
  // the row's minima and their columns.
  PerThreadVector<std::vector<std::int32_t>> padded, best, arg;
};

void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out, DistanceWorkspace& ws);

}  // namespace thinobs::simd
