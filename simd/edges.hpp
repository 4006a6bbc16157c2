#pragma once
// SIMD stage 1, edges: the same integer steps as ref/edges.cpp, on xsimd
// batches of int32 lanes and over all cores (OpenMP rows and row bands). Its output equals
// the reference's bit for bit (tests/test_simd.cpp).
#include <vector>

#include "simd/isa.hpp"
#include "simd/per_thread.hpp"
#include "stages/stages.hpp"

namespace thinobs::simd {
inline namespace THINOBS_SIMD_ISA {

// Buffers kept from frame to frame: after the first frame of a size, no allocation.
struct EdgeWorkspace {
  int width = 0, height = 0;
  std::vector<std::int32_t> rows0, rows1;  // the row passes of the two blurs
  std::vector<std::int32_t> blur0, dog;    // the finer blur and the DoG, rows of width + 2 (a replicated column each side)
  std::vector<std::uint8_t> level;         // 0 nothing, 1 weak candidate, 2 strong
  // 1 where a zero crossing is, whatever its strength; 3 where the thin-structure boost could raise its level
  std::vector<std::uint8_t> crossing;
  std::vector<std::int16_t> grad_x, grad_y;  // the finer blur's gradient (the flank test's)
  PerThreadVector<std::vector<cv::Point>> stack;  // hysteresis, per row band: pixels still to grow from
  PerThreadVector<std::vector<std::int32_t>> padded;  // per thread: one grey row with its border
  PerThreadVector<std::vector<const std::int32_t*>> tap_rows;  // per thread: the row-pass rows of one output row's taps
  std::vector<int> band_first;  // per row band (one per thread) the index of its first edge, and the total last
};

void edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out, EdgeWorkspace& ws);

}  // namespace THINOBS_SIMD_ISA
}  // namespace thinobs::simd
