#pragma once
// One value per thread, each on its own cache lines: threads that grow their
// own vectors side by side in one array would otherwise share the lines that
// hold the vectors' end pointers, and every push_back would bounce them
// between the cores (it cost the search a sixth of its time).
#include <vector>

#include "simd/isa.hpp"

namespace thinobs::simd {
inline namespace THINOBS_SIMD_ISA {

template <class T>
struct alignas(64) PerThread {
  T value;
};

template <class T>
using PerThreadVector = std::vector<PerThread<T>>;

}  // namespace THINOBS_SIMD_ISA
}  // namespace thinobs::simd
