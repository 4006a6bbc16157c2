#pragma once
// The SIMD width of this build: xsimd's best instruction set among those the
// compiler flags enable (cmake/SimdArch.cmake chooses them at configure time).
#include <cstdint>
#include <xsimd/xsimd.hpp>

namespace thinobs::simd {

using Lanes = xsimd::batch<std::int32_t>;
constexpr int kLanes = static_cast<int>(Lanes::size);

// The instruction set's name ("avx512bw", "avx2", "sse2", "neon64", ...).
inline const char* instruction_set() { return xsimd::default_arch::name(); }

}  // namespace thinobs::simd
