#pragma once
// The SIMD width of this build: xsimd's best instruction set among those the
// compiler flags enable (cmake/SimdArch.cmake chooses them at configure time).
#include <cstdint>
#include <xsimd/xsimd.hpp>

namespace thinobs::simd {

using Lanes = xsimd::batch<std::int32_t>;
constexpr int kLanes = static_cast<int>(Lanes::size);

// Calls f(i) for each i in [0, n) with bytes[i] == value, in order, skipping
// whole lane groups of other bytes (edge maps are mostly empty).
template <class F>
void for_each_byte_equal(const std::uint8_t* bytes, int n, std::uint8_t value, F&& f) {
  using Bytes = xsimd::batch<std::uint8_t>;
  constexpr int kBytes = static_cast<int>(Bytes::size);
  const Bytes v(value);
  int i = 0;
  for (; i + kBytes <= n; i += kBytes)
    if (xsimd::any(Bytes::load_unaligned(bytes + i) == v))
      for (int k = i; k < i + kBytes; ++k)
        if (bytes[k] == value) f(k);
  for (; i < n; ++i)
    if (bytes[i] == value) f(i);
}

// The instruction set's name ("avx512bw", "avx2", "sse2", "neon64", ...).
inline const char* instruction_set() { return xsimd::default_arch::name(); }

}  // namespace thinobs::simd
