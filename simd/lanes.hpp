#pragma once
// The SIMD width of this copy of simd/ (isa.hpp): xsimd's best instruction
// set among those its compiler flags enable (cmake/SimdTargets.cmake).
#include <cstdint>
#include <xsimd/xsimd.hpp>

#include "simd/isa.hpp"

namespace thinobs::simd {
inline namespace THINOBS_SIMD_ISA {

using Lanes = xsimd::batch<std::int32_t>;
constexpr int kLanes = static_cast<int>(Lanes::size);

// Lanes::gather(base, offsets): xsimd 8.1's AVX2 and AVX-512 overloads for
// 32-bit gathers never match (their enable_if is a non-type parameter of type
// void), so its generic one loads lane by lane. This calls the instruction.
inline Lanes gather(const std::int32_t* base, const Lanes& offsets) {
#if XSIMD_WITH_AVX512F
  static_assert(Lanes::size == 16, "AVX-512 lanes");
  return _mm512_i32gather_epi32(offsets, base, 4);
#elif XSIMD_WITH_AVX2
  static_assert(Lanes::size == 8, "AVX2 lanes");
  return _mm256_i32gather_epi32(base, offsets, 4);
#else
  return Lanes::gather(base, offsets);
#endif
}

using FloatLanes = xsimd::batch<float>;
static_assert(FloatLanes::size == Lanes::size, "float and int32 lanes of one width");

inline FloatLanes gather(const float* base, const Lanes& offsets) {
#if XSIMD_WITH_AVX512F
  return _mm512_i32gather_ps(offsets, base, 4);
#elif XSIMD_WITH_AVX2
  return _mm256_i32gather_ps(base, offsets, 4);
#else
  return FloatLanes::gather(base, offsets);
#endif
}

// Lane k of the result is lane k - 1 of `now`; lane 0 is the last lane of `before`.
inline Lanes shift_in(const Lanes& now, const Lanes& before) {
#if XSIMD_WITH_AVX512F
  return _mm512_alignr_epi32(now, before, kLanes - 1);
#else
  alignas(64) std::int32_t both[2 * kLanes];
  before.store_aligned(both);
  now.store_aligned(both + kLanes);
  return Lanes::load_unaligned(both + kLanes - 1);
#endif
}

// Bit k set where lane k is true (lane order; for visiting few true lanes
// without a branch per lane).
inline unsigned lane_bits(const xsimd::batch_bool<std::int32_t>& b) {
#if XSIMD_WITH_AVX512F
  return static_cast<unsigned>(static_cast<__mmask16>(b));
#elif XSIMD_WITH_AVX2
  return static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(b)));
#elif XSIMD_WITH_SSE2
  return static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(b)));
#else
  alignas(64) std::int32_t bit_of[kLanes];
  for (int k = 0; k < kLanes; ++k) bit_of[k] = 1 << k;
  return static_cast<unsigned>(xsimd::hadd(xsimd::select(b, Lanes::load_aligned(bit_of), Lanes(0))));
#endif
}

// Stores the lanes of `v` whose bit is set in `bits`, in lane order, at `out`
// and returns how many: a branch-free append (a walk's branch on whether a
// lane group found anything mispredicts about every other group, and waits for
// the gather). Writes up to kLanes values at `out`.
inline int append_lanes(std::int32_t* out, const Lanes& v, unsigned bits) {
#if XSIMD_WITH_AVX512F
  // Compressed in a register, then stored: a compressing store to memory is microcoded on some CPUs.
  _mm512_storeu_si512(out, _mm512_maskz_compress_epi32(static_cast<__mmask16>(bits), v));
  return __builtin_popcount(bits);
#else
  alignas(64) std::int32_t lanes[kLanes];
  v.store_aligned(lanes);
  int n = 0;
  for (int k = 0; k < kLanes; ++k) out[n] = lanes[k], n += static_cast<int>((bits >> k) & 1u);
  return n;
#endif
}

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

}  // namespace THINOBS_SIMD_ISA
}  // namespace thinobs::simd
