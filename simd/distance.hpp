#pragma once
// SIMD stage 2, distance: ref/distance.cpp's two phases, the first (per
// column) on xsimd lanes across columns, the second (the lower envelope, serial
// along a row: ref::lower_envelope) over the cores. Equal to the reference.
#include <vector>

#include "host/stages.hpp"
#include "simd/per_thread.hpp"

namespace thinobs::simd {

// Buffers kept from frame to frame: after the first frame of a size, no allocation.
struct DistanceWorkspace {
  int width = 0, height = 0;
  std::vector<std::int32_t> col_sq, col_row;  // phase 1: per pixel, its column's nearest edge
  std::vector<std::int32_t> above, below;     // phase 1: the running nearest edge row per column
  PerThreadVector<std::vector<int>> scratch;  // phase 2, per thread: s, t, argmin, minimum (4 W)
};

void distance(const EdgeMap& edges, DistanceField& out, DistanceWorkspace& ws);

}  // namespace thinobs::simd
