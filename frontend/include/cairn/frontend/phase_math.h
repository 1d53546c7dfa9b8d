#pragma once
// Branch-free cos/sin and atan2 for fringe decoding (structured_light.h) and the fringe simulation
// (cairn::datasets, which must render with the same cos/sin to give the same images). libm's
// versions were a third of a structured-light frame (15 cos per pixel to render the patterns, 5
// atan2 per pixel to decode them); these are inline polynomials, accurate to 1e-13 (sincos, double)
// and 2e-7 rad (atan2, float: the images are 8-bit or float, the phases are stored as float).
// Rounding uses the 1.5 * 2^52 trick instead of std::nearbyint, which is a libm call without
// SSE4.1; it needs round-to-nearest (the default) and no -ffast-math (not used by this project).

#include <cmath>
#include <cstdint>
#include <cstring>

// GCC keeps a floating-point select (`a < b ? a : b`, std::min) as a branch, which stops a loop
// from vectorising, unless it may assume that comparisons raise no floating-point exceptions
// (-fno-trapping-math, clang's default). Nothing here reads the exception flags, and the results
// are the same bits. For leaf loops only: a function with its own optimisation options cannot
// inline std::min and the like, so write the selects out there.
#if defined(__GNUC__) && !defined(__clang__)
#define CAIRN_NO_TRAPPING_MATH __attribute__((optimize("no-trapping-math")))
#else
#define CAIRN_NO_TRAPPING_MATH
#endif

namespace cairn::internal {

constexpr double kPhasePi = 3.14159265358979323846;
constexpr double kPhaseTwoPi = 2.0 * kPhasePi;

// Nearest integer (ties to even) of |x| < 2^51, as a double.
inline double RoundToInt(double x) {
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52
  return (x + kShift) - kShift;
}

// cos(2 pi t) and sin(2 pi t) for |t| < 2^49 turns. The nearest quarter turn q is split off
// (exactly: 4 t - q is exact in double for these t), the rest r = t - q / 4 is in [-1/8, 1/8] where
// degree-11/10 Chebyshev fits (mpmath chebyfit, max error 3e-15 / 6e-14) are used, and the quarter
// turns are applied with bit operations on the results (swap for odd q, sign flips), so the loop
// calling it vectorises.
inline void SinCosTurns(double t, double* cos_out, double* sin_out) {
  constexpr double kShift = 6755399441055744.0;
  const double shifted = 4.0 * t + kShift;
  const double q = shifted - kShift;
  std::uint64_t q_bits;  // the low bits of the shifted mantissa are q (two's complement)
  std::memcpy(&q_bits, &shifted, sizeof q_bits);
  const double r = t - 0.25 * q;
  const double z = r * r;
  const double s = r * (6.2831853071795595727 +
                        z * (-41.341702240275780487 +
                             z * (81.605249183483940309 +
                                  z * (-76.705834458451285258 +
                                       z * (42.055569255944987248 + z * -14.916565118819118365)))));
  const double c = 0.99999999999994441026 +
                   z * (-19.739208801922547627 +
                        z * (64.939393831348304908 +
                             z * (-85.456764937194063695 +
                                  z * (60.23818359301454246 + z * -26.058123753882792466))));
  // q mod 4: 0 -> (c, s), 1 -> (-s, c), 2 -> (-c, -s), 3 -> (s, -c).
  std::uint64_t c_bits, s_bits;
  std::memcpy(&c_bits, &c, sizeof c_bits);
  std::memcpy(&s_bits, &s, sizeof s_bits);
  const std::uint64_t odd = 0 - (q_bits & 1u);  // all ones for odd q
  std::uint64_t cos_bits = (s_bits & odd) | (c_bits & ~odd);
  std::uint64_t sin_bits = (c_bits & odd) | (s_bits & ~odd);
  cos_bits ^= ((q_bits + 1u) & 2u) << 62;  // q = 1, 2: negate the cosine
  sin_bits ^= (q_bits & 2u) << 62;         // q = 2, 3: negate the sine
  std::memcpy(cos_out, &cos_bits, sizeof cos_bits);
  std::memcpy(sin_out, &sin_bits, sizeof sin_bits);
}

inline std::int32_t FloatBits(float f) {
  std::int32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
inline float BitsFloat(std::int32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}
// mask ? a : b for a mask of all ones or all zeros, without a branch.
inline float SelectBits(std::int32_t mask, float a, float b) {
  return BitsFloat((FloatBits(a) & mask) | (FloatBits(b) & ~mask));
}

// atan2(y, x) in [-pi, pi] in single precision, absolute error about 2e-7 rad (float rounding; the
// fit itself is good to 7.7e-9), with libm's signs of zero (atan2(+-0, -0) = +-pi). The ratio of
// the smaller to the larger magnitude is reduced to [0, tan(pi/8)] with atan(a) = pi/4 + atan((a -
// 1) / (a + 1)) (one division either way), then a degree-9 odd Chebyshev fit of atan (mpmath
// chebyfit). The octant corrections are bit selects: written as `c ? a - b : a` they stay branches
// (see CAIRN_NO_TRAPPING_MATH), which mispredict half the time on phases. Only 32-bit operations
// (non-negative floats order like their bit patterns as signed integers), so loops over it
// vectorise 4 wide even with SSE2 alone.
inline float FastAtan2f(float y, float x) {
  constexpr float kTanPi8 = 0.41421356237309504880f;
  constexpr float kPi = 3.14159265358979323846f;
  const float ax = std::fabs(x), ay = std::fabs(y);
  const std::int32_t swap = -static_cast<std::int32_t>(FloatBits(ay) > FloatBits(ax));
  const float big = SelectBits(swap, ay, ax), small = SelectBits(swap, ax, ay);
  const std::int32_t upper =
      -static_cast<std::int32_t>(FloatBits(small) > FloatBits(kTanPi8 * big));
  const float num = SelectBits(upper, small - big, small);
  float den = SelectBits(upper, small + big, big);
  // x = y = 0: num = 0, any non-zero denominator.
  den = SelectBits(-static_cast<std::int32_t>(FloatBits(den) == 0), 1.0f, den);
  const float b = num / den;
  const float t = b * b;
  const float p =
      0.999999981265f + t * (-0.333327857719f +
                             t * (0.199740824155f + t * (-0.138484902123f + t * 0.0797629180679f)));
  float r = b * p + BitsFloat(FloatBits(0.25f * kPi) & upper);
  r = SelectBits(swap, 0.5f * kPi - r, r);
  r = SelectBits(FloatBits(x) >> 31, kPi - r, r);  // arithmetic shift: all ones for x < 0 (or -0)
  return std::copysign(r, y);
}

}  // namespace cairn::internal
