/* The real-valued formulas of the data-parallel stages, written once for all
 * three backends: this file compiles as C++ (stages/stages.hpp includes it; ref/
 * and simd/ call it) and as OpenCL C (the build puts it in front of the
 * kernels of kernels/). Same expressions, same order, no fused multiply-add
 * (-ffp-contract=off on the host, FP_CONTRACT OFF on the device) and correctly
 * rounded division and square root: every backend gets the same bits.
 * Plain C: scalars in, pointers for what comes out. The search's formulas
 * are also C++ templates over Real (float, or xsimd lanes of floats for
 * simd/): branch-free, each result chosen by THINOBS_PICK among values all
 * computed, so that a lane gets the bits of the scalar call. */
#ifndef THINOBS_STAGE_FORMULAS_H
#define THINOBS_STAGE_FORMULAS_H

#ifdef __cplusplus
#include <cmath>
#include <cstdlib>
#include <cstring>
static_assert(sizeof(long) == 8, "OpenCL C's long is 64 bits: the host's must be too");
#define THINOBS_DEVICE_SQRT(x) sqrt(x)
#define THINOBS_DEVICE_DIV(a, b) ((a) / (b))
#define THINOBS_GENERIC template <class Real>
#define THINOBS_MASK auto
#define THINOBS_PICK(c, a, b) pick(c, a, b)
namespace thinobs::formulas {
using std::abs;  // of ints
using std::floor;
using std::sqrt;
inline float pick(bool c, float a, float b) { return c ? a : b; }
template <class Mask, class Batch>  // xsimd lanes: their select, found by argument
Batch pick(const Mask& c, const Batch& a, const Batch& b) {
  return select(c, a, b);
}
inline unsigned int float_bits(float f) {
  unsigned int u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
inline float bits_float(unsigned int u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}
#else
#pragma OPENCL FP_CONTRACT OFF
/* The device's own division and square root. Built with ROUNDING_ULPS =
 * N > 0 ($THINOBS_OPENCL_ROUNDING_ULPS, a test's knob) they stand for a
 * device that rounds them N ulp off the correct result, up or down by a bit
 * of it, and flushes denormals: what OpenCL 1.2 allows (3 ulp for sqrt, 2.5
 * for division) and more. */
#if defined(ROUNDING_ULPS) && ROUNDING_ULPS > 0
static inline float rounded_off(float v) {
  if (v == 0.0f || !isfinite(v)) return v;
  const float toward = (as_uint(v) >> 4) & 1u ? INFINITY : -INFINITY;
  for (int k = 0; k < ROUNDING_ULPS; ++k) v = nextafter(v, toward);
  return v;
}
#define THINOBS_DEVICE_SQRT(x) rounded_off(sqrt(x))
#define THINOBS_DEVICE_DIV(a, b) rounded_off((a) / (b))
#else
#define THINOBS_DEVICE_SQRT(x) sqrt(x)
#define THINOBS_DEVICE_DIV(a, b) ((a) / (b))
#endif
#define THINOBS_GENERIC
#define THINOBS_MASK int
#define THINOBS_PICK(c, a, b) ((c) ? (a) : (b))
#define Real float
static inline unsigned int float_bits(float f) { return as_uint(f); }
static inline float bits_float(unsigned int u) { return as_float(u); }
#endif

/* Division and square root correctly rounded (to nearest, ties to even) in
 * integer arithmetic, whatever the device's own: what the kernels use where
 * the device does not report CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT
 * (SOFT_DIVIDE_SQRT), so that they still give the host's bits. Normal
 * operands and results; zeros, denormals, infinities, NaNs and negative
 * roots take the device's own (in the stages: a zero numerator, exact
 * anywhere, or a quotient that is not used). tests/test_rounded_arithmetic.cpp
 * checks both against the host's IEEE operations. */
static inline float divide_exactly_rounded(float a, float b) {
  const unsigned int ua = float_bits(a), ub = float_bits(b);
  const int ea = (int)((ua >> 23) & 0xffu), eb = (int)((ub >> 23) & 0xffu);
  if (ea == 0 || eb == 0 || ea == 255 || eb == 255) return THINOBS_DEVICE_DIV(a, b);
  const unsigned long ma = (ua & 0x7fffffu) | 0x800000u, mb = (ub & 0x7fffffu) | 0x800000u;
  /* ma / mb in (1/2, 2) to 25 or 26 bits, the rest as a remainder */
  const unsigned long n = ma << 25, q = n / mb;
  const int extra = q >= (1ul << 25) ? 2 : 1; /* bits past the 24 kept */
  const unsigned long rest = q & ((1ul << extra) - 1ul), halfway = 1ul << (extra - 1);
  unsigned long m = q >> extra;
  int e = ea - eb + 125 + extra;
  if (rest > halfway || (rest == halfway && (n != q * mb || (m & 1ul)))) ++m;
  if (m == (1ul << 24)) m >>= 1, ++e;
  if (e <= 0 || e >= 255) return THINOBS_DEVICE_DIV(a, b); /* the quotient under- or overflows */
  return bits_float(((ua ^ ub) & 0x80000000u) | ((unsigned int)e << 23) | ((unsigned int)m & 0x7fffffu));
}
static inline float sqrt_exactly_rounded(float x) {
  const unsigned int ux = float_bits(x);
  const int ex = (int)(ux >> 23); /* with the sign: a negative x is the device's */
  if (ex == 0 || ex >= 255) return THINOBS_DEVICE_SQRT(x);
  const unsigned long mx = (ux & 0x7fffffu) | 0x800000u;
  /* x = n 2^(2p) with n of 49 or 50 bits: its root s has 25 bits, 24 and a rounding bit */
  const int odd = (ex - 150) & 1;
  const unsigned long n = mx << (odd ? 25 : 26);
  const int p = odd ? (ex - 151) / 2 - 12 : (ex - 150) / 2 - 13;
  unsigned long s = (unsigned long)THINOBS_DEVICE_SQRT((float)n); /* a few units off */
  while (s * s > n) --s;
  while ((s + 1ul) * (s + 1ul) <= n) ++s;
  unsigned long m = s >> 1;
  int e = p + 151;
  if ((s & 1ul) && (s * s != n || (m & 1ul))) ++m;
  if (m == (1ul << 24)) m >>= 1, ++e;
  return bits_float(((unsigned int)e << 23) | ((unsigned int)m & 0x7fffffu));
}

/* Every division and square root of the stages. */
#if !defined(__cplusplus) && defined(SOFT_DIVIDE_SQRT) && SOFT_DIVIDE_SQRT
#define THINOBS_SQRT(x) sqrt_exactly_rounded(x)
#define THINOBS_DIV(a, b) divide_exactly_rounded((a), (b))
#else
#define THINOBS_SQRT(x) THINOBS_DEVICE_SQRT(x)
#define THINOBS_DIV(a, b) THINOBS_DEVICE_DIV(a, b)
#endif

/* The distance transform's "no edge near enough in this column": large, yet
 * sums stay in 32 bits. */
#define THINOBS_FAR_SQUARED (1 << 29)

/* Where the DoG's zero line crosses one axis near a crossing pixel: linear
 * interpolation towards the neighbour of the other sign (zero counts as
 * positive), the nearer one when both are: the one of the larger DoG step,
 * told in integers (a device's division could tip the comparison of the
 * quotients). *found = 0 when neither is. */
static inline float axis_crossing(int dog, int before, int after, int* found) {
  const int positive = dog >= 0;
  float best = 0.0f;
  *found = 0;
  if ((after >= 0) != positive) {
    best = THINOBS_DIV((float)dog, (float)(dog - after));
    *found = 1;
  }
  if ((before >= 0) != positive) {
    const float t = THINOBS_DIV(-(float)dog, (float)(dog - before));
    /* |t| < |best|, exactly: a zero dog gives 0 either way */
    if (!*found || (dog != 0 && abs(dog - before) > abs(dog - after))) best = t;
    *found = 1;
  }
  return best;
}

/* The crossing's offset from the pixel centre: the point of the zero line
 * nearest to the centre, the line through the axis crossings. */
static inline void subpixel_offset(int dog, int left, int right, int up, int down, float* dx, float* dy) {
  int on_x = 0, on_y = 0;
  const float ox = axis_crossing(dog, left, right, &on_x), oy = axis_crossing(dog, up, down, &on_y);
  *dx = on_x ? ox : 0.0f;
  *dy = on_y ? oy : 0.0f;
  if (on_x && on_y) {
    const float d2 = ox * ox + oy * oy;
    if (d2 > 0.0f) {
      *dx = THINOBS_DIV(ox * oy * oy, d2);
      *dy = THINOBS_DIV(ox * ox * oy, d2);
    }
  }
}

/* A thin structure's flanks. The DoG of a line narrower than the blur has a
 * crossing on either side of it, a few pixels apart, with gradients of
 * opposite direction; its gradient is weaker than a step's of the same
 * contrast by about the line's width over the blur (a pixel-wide line's is a
 * third), so a threshold set for steps loses wires first. A crossing whose
 * first crossing along its gradient line, either way within THINOBS_LINE_REACH
 * px, is such a partner counts 3 times as strong (THINOBS_LINE_BOOST_SQ on
 * squared magnitudes) against both thresholds. The walk
 * takes the steps d = 1, 2, ... at the pixel floor(d n + 1/2) from the pixel,
 * n the unit gradient (line_direction once, line_offset a step); the partner
 * test is in integers (gradients in the edges stage's units). */
#define THINOBS_LINE_REACH 8
#define THINOBS_LINE_BOOST_SQ 9 /* the boost, 3, squared: on squared magnitudes */

static inline void line_direction(int gx, int gy, float* nx, float* ny) {
  const float m = THINOBS_SQRT((float)(gx * gx + gy * gy));
  *nx = THINOBS_DIV((float)gx, m);
  *ny = THINOBS_DIV((float)gy, m);
}

/* Whether a sqrt(M) <= q, exactly (a and q whole, M >= 0). */
static inline int root_times_at_most(long a, long M, long q) {
  return a <= 0 ? (q >= 0 || a * a * M >= q * q) : (q >= 0 && a * a * M <= q * q);
}

/* One coordinate of step d: d g / |g| rounded half up, g that coordinate of
 * the gradient, M = |g|^2 > 0, n = g / |g| as line_direction gave it. The
 * float estimate decides unless it lies within 1/1000 of a rounding
 * boundary; there the integers do ((2k - 1) |g| <= 2 d g < (2k + 1) |g|).
 * So every device visits the same pixels, however it rounds square root and
 * division (OpenCL 1.2 allows 3 and 2.5 ulp): it changes only which side of
 * the boundary the estimate falls. Gradients are at most 2 * 255 * 16 a
 * component: a * a * M stays below 2^35. */
#if defined(__OPENCL_C_VERSION__) && defined(__clang__)
#define THINOBS_RARELY __attribute__((noinline)) /* kept out of the walk's loop, which it seldom enters */
#else
#define THINOBS_RARELY
#endif
static THINOBS_RARELY int line_offset_exact(int d, int k, int g, int M) {
  const long q = 2L * d * g; /* the estimate is off by one at most */
  k -= !root_times_at_most(2L * k - 1, M, q);
  k += root_times_at_most(2L * k + 1, M, q);
  return k;
}
static inline int line_offset(int d, float n, int g, int M) {
  const float v = (float)d * n + 0.5f;
  const int k = (int)floor(v);
  const float above = v - (float)k;
  return above > 0.001f && above < 0.999f ? k : line_offset_exact(d, k, g, M);
}

/* Opposite directions within about 37 degrees (cos <= -0.8), magnitudes
 * within a factor 2.5 either way. */
static inline int line_partners(int gx, int gy, int qgx, int qgy) {
  const long m2 = (long)gx * gx + (long)gy * gy, q2 = (long)qgx * qgx + (long)qgy * qgy;
  const long dot = (long)gx * qgx + (long)gy * qgy;
  return dot < 0 && 25 * dot * dot >= 16 * m2 * q2 && 25 * q2 >= 4 * m2 && 4 * q2 <= 25 * m2;
}

/* Within this cosine of parallel (about 84 degrees between a search line and
 * an edge's normal) a tenth of a pixel across moves the crossing a pixel
 * along: the crossing's projection onto the line stands in. */
#define THINOBS_PARALLEL_COS 0.1f

/* Where a candidate edge (its crossing s, its gradient g) lies along the line
 * origin + t * dir: where the line crosses the edge. Which of the two is
 * decided without a division or square root (dir.g against the cosine times
 * |g|, squared), so that every device decides alike. */
THINOBS_GENERIC static inline Real position_on_line(Real origin_x, Real origin_y, Real dir_x, Real dir_y, Real sx,
                                                    Real sy, Real gx, Real gy) {
  const Real ox = sx - origin_x, oy = sy - origin_y;
  const Real m2 = gx * gx + gy * gy;
  const Real m = THINOBS_SQRT(m2);
  const Real along = ox * dir_x + oy * dir_y;
  const Real nx = THINOBS_DIV(gx, m), ny = THINOBS_DIV(gy, m); /* not finite when m is 0: not picked then */
  const Real crossing = THINOBS_DIV(ox * nx + oy * ny, dir_x * nx + dir_y * ny);
  const Real across = dir_x * gx + dir_y * gy;
  return THINOBS_PICK((m2 > 0.0f) && !(across * across < THINOBS_PARALLEL_COS * THINOBS_PARALLEL_COS * m2), crossing,
                      along);
}

/* The search's candidate check: gradient magnitudes within a factor whose
 * square is ratio2 either way, directions within an angle whose squared
 * cosine is cos_max2 (the dot product's sign kept). */
THINOBS_GENERIC static inline THINOBS_MASK gradients_match(Real qgx, Real qgy, Real cgx, Real cgy, float ratio2,
                                                           float cos_max2) {
  const Real q2 = qgx * qgx + qgy * qgy, c2 = cgx * cgx + cgy * cgy;
  const Real dot = qgx * cgx + qgy * cgy;
  return (q2 > 0.0f) && (c2 > 0.0f) && !(c2 > ratio2 * q2) && !(q2 > ratio2 * c2) && (dot > 0.0f) &&
         (dot * dot >= cos_max2 * q2 * c2);
}

/* Count, mean and variance of candidate positions taken one at a time in the
 * order found (Welford's update, in float: one pass, no list, no double). */
THINOBS_GENERIC static inline void summary_add(Real* n, Real* mean, Real* m2, Real t) {
  *n += 1.0f;
  const Real d = t - *mean;
  *mean += THINOBS_DIV(d, *n);
  *m2 += d * (t - *mean);
}

#ifdef __cplusplus
/* The flank walk itself, for the host's backends (kernels/edges.cl's
 * boost_lines takes the same steps): is (x, y), a crossing in a W x H image,
 * a thin structure's flank? crossing(u, v) tells whether (u, v) holds a
 * crossing, gradient(u, v, &gx, &gy) gives its gradient. */
template <class Crossing, class Gradient>
inline bool line_flank(int x, int y, int W, int H, Crossing crossing, Gradient gradient) {
  int gx = 0, gy = 0;
  gradient(x, y, &gx, &gy);
  float nx = 0, ny = 0;
  line_direction(gx, gy, &nx, &ny);
  const int M = gx * gx + gy * gy;
  for (const int side : {1, -1}) {
    int last_x = x, last_y = y;
    for (int d = 1; d <= THINOBS_LINE_REACH; ++d) {
      const int qx = x + line_offset(side * d, nx, gx, M), qy = y + line_offset(side * d, ny, gy, M);
      if (qx < 0 || qy < 0 || qx >= W || qy >= H) break;
      if (qx == last_x && qy == last_y) continue;
      last_x = qx, last_y = qy;
      if (!crossing(qx, qy)) continue;
      int qgx = 0, qgy = 0;
      gradient(qx, qy, &qgx, &qgy);
      if (line_partners(gx, gy, qgx, qgy)) return true;
      break;  // the first crossing met decides this side
    }
  }
  return false;
}
}  // namespace thinobs::formulas
#endif
#ifndef __cplusplus
#undef Real
#else
#undef THINOBS_SQRT /* the kernels' too */
#undef THINOBS_DIV
#undef THINOBS_DEVICE_SQRT
#undef THINOBS_DEVICE_DIV
#endif
#undef THINOBS_GENERIC
#undef THINOBS_MASK
#undef THINOBS_PICK
#endif
