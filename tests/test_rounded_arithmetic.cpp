// stages/formulas.h's division and square root in integer arithmetic (what
// the kernels use on a device that does not round correctly) against the
// host's IEEE operations, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "stages/formulas.h"

using namespace thinobs::formulas;

namespace {

// Equal bits, or both NaN.
bool same(float a, float b) { return float_bits(a) == float_bits(b) || (std::isnan(a) && std::isnan(b)); }

// A float of random bits with its exponent field in [lo, hi].
float random_float(std::mt19937& rng, unsigned lo, unsigned hi) {
  const unsigned e = std::uniform_int_distribution<unsigned>(lo, hi)(rng);
  return bits_float((rng() & 0x807fffffu) | (e << 23));
}

}  // namespace

TEST(RoundedArithmetic, SquareRootOfEveryMantissaAtBothExponentParities) {
  long wrong = 0;
  for (unsigned u = float_bits(1.0f); u < float_bits(4.0f); ++u) wrong += !same(sqrt_exactly_rounded(bits_float(u)), std::sqrt(bits_float(u)));
  EXPECT_EQ(wrong, 0);
}

TEST(RoundedArithmetic, SquareRootAcrossExponentsAndAtTheEdges) {
  std::mt19937 rng(3);
  long wrong = 0;
  for (int i = 0; i < 2'000'000; ++i) {
    const float x = std::abs(random_float(rng, 1, 254));
    wrong += !same(sqrt_exactly_rounded(x), std::sqrt(x));
  }
  EXPECT_EQ(wrong, 0);
  const float edges[] = {0.0f, -0.0f, std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(),
                         std::numeric_limits<float>::max(), std::numeric_limits<float>::infinity(), -1.0f,
                         std::numeric_limits<float>::quiet_NaN(), std::nextafter(1.0f, 0.0f), std::nextafter(4.0f, 8.0f)};
  for (const float x : edges) EXPECT_TRUE(same(sqrt_exactly_rounded(x), std::sqrt(x))) << x;
}

TEST(RoundedArithmetic, DivisionOfRandomFloatsAndOfWhatTheStagesDivide) {
  std::mt19937 rng(5);
  long wrong = 0;
  for (int i = 0; i < 4'000'000; ++i) {
    // Wide exponents: quotients that under- and overflow take the fallback.
    const float a = random_float(rng, 1, 254), b = random_float(rng, 1, 254);
    wrong += !same(divide_exactly_rounded(a, b), a / b);
  }
  // The subpixel crossings' quotients of DoG values, and near-ties: mantissas of all ones and all zeros.
  for (int n = -400; n <= 400; ++n)
    for (int d = -400; d <= 400; ++d) wrong += !same(divide_exactly_rounded(float(n), float(d)), float(n) / float(d));
  for (unsigned ma : {0x000000u, 0x7fffffu, 0x400000u, 0x000001u})
    for (unsigned mb : {0x000000u, 0x7fffffu, 0x3fffffu, 0x000001u}) {
      const float a = bits_float(0x3f800000u | ma), b = bits_float(0x3f800000u | mb);
      wrong += !same(divide_exactly_rounded(a, b), a / b) + !same(divide_exactly_rounded(-a, b), -a / b);
    }
  EXPECT_EQ(wrong, 0);
  const float inf = std::numeric_limits<float>::infinity(), tiny = std::numeric_limits<float>::denorm_min();
  for (const auto& [a, b] : {std::pair{1.0f, 0.0f}, {0.0f, 1.0f}, {0.0f, 0.0f}, {inf, 2.0f}, {2.0f, inf}, {tiny, 2.0f},
                             {1.0f, tiny}, {std::numeric_limits<float>::max(), 0.5f}, {std::numeric_limits<float>::min(), 3.0f}})
    EXPECT_TRUE(same(divide_exactly_rounded(a, b), a / b)) << a << " / " << b;
}

// The long checks, by hand (20 s): thinobs_tests --gtest_also_run_disabled_tests --gtest_filter='RoundedArithmetic.DISABLED_*'
TEST(RoundedArithmetic, DISABLED_SquareRootOfEveryNonNegativeFloat) {
  long wrong = 0;
  for (unsigned u = 0; u < 0x7f800000u; ++u) wrong += !same(sqrt_exactly_rounded(bits_float(u)), std::sqrt(bits_float(u)));
  EXPECT_EQ(wrong, 0) << "of 2^31 - 2^23";
}

TEST(RoundedArithmetic, DISABLED_DivisionOfFourHundredMillionPairsOfAnyBits) {
  std::mt19937 rng(7);
  long wrong = 0;
  for (long i = 0; i < 400'000'000L; ++i) {
    const float a = bits_float(rng()), b = bits_float(rng());
    wrong += !same(divide_exactly_rounded(a, b), a / b);
  }
  EXPECT_EQ(wrong, 0);
}
