#pragma once
// SIMD stage 2, distance: ref/distance.cpp's two phases on xsimd lanes, the
// first (per column) across columns, the second (the window of columns
// within max_px) across a row's pixels, both a strip of rows at a time,
// strips over the cores. Equal to the
// reference, tie rule included.
#include <vector>

#include "simd/isa.hpp"
#include "simd/per_thread.hpp"
#include "stages/stages.hpp"

namespace thinobs::simd {
inline namespace THINOBS_SIMD_ISA {

// One thread's buffers for a strip of rows: phase 1's nearest edge row and
// squared distance per pixel of the strip, its running rows per column; phase
// 2's row of col_sq with max_px of "far" each side, the row's minima and their columns.
struct DistanceStrip {
  std::vector<std::int32_t> col_sq, col_row, above, below;
  std::vector<std::int32_t> padded, best, arg;
};

// Buffers kept from frame to frame: after the first frame of a size, no allocation.
struct DistanceWorkspace {
  int width = 0, height = 0, radius = -1;
  PerThreadVector<DistanceStrip> strip;
};

void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out, DistanceWorkspace& ws);

}  // namespace THINOBS_SIMD_ISA
}  // namespace thinobs::simd
