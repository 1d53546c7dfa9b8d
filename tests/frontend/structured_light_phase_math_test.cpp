// phase_math.h, the branch-free cos/sin and atan2 of fringe simulation and decoding, against libm.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "cairn/frontend/phase_math.h"

namespace cairn::internal {
namespace {

TEST(StructuredLightPhaseMath, SinCosTurnsMatchesLibm) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> turns(-200.0, 200.0);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    // Multiples of 1/8 turn (the quadrant boundaries and the reduction's ends) and random turns.
    const double t = i < 4000 ? (i - 2000) / 8.0 : turns(rng);
    double c, s;
    SinCosTurns(t, &c, &s);
    // Reference in long double on the reduced angle: 2 pi t itself loses bits for large t.
    const long double r = static_cast<long double>(t) - std::round(static_cast<long double>(t));
    const long double angle = 2.0L * 3.141592653589793238462643383279503L * r;
    worst = std::max({worst, static_cast<double>(std::abs(c - std::cos(angle))),
                      static_cast<double>(std::abs(s - std::sin(angle)))});
  }
  EXPECT_LT(worst, 1e-13);
}

TEST(StructuredLightPhaseMath, FastAtan2fMatchesLibmWithItsSigns) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<float> v(-600.0f, 600.0f);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const float y = i % 3 ? v(rng) : std::round(v(rng)), x = i % 5 ? v(rng) : std::round(v(rng));
    worst = std::max(worst, std::abs(static_cast<double>(FastAtan2f(y, x)) -
                                     std::atan2(static_cast<double>(y), x)));
  }
  EXPECT_LT(worst, 5e-7);
  // Axes and zeros, as std::atan2.
  for (float y : {0.0f, -0.0f, 1.0f, -1.0f, 3.0f})
    for (float x : {0.0f, -0.0f, 1.0f, -1.0f, -3.0f})
      EXPECT_NEAR(FastAtan2f(y, x), std::atan2(y, x), 5e-7) << y << " " << x;
  EXPECT_EQ(std::signbit(FastAtan2f(-0.0f, 1.0f)), std::signbit(std::atan2(-0.0f, 1.0f)));
}

TEST(StructuredLightPhaseMath, RoundToIntRoundsToNearest) {
  EXPECT_EQ(RoundToInt(2.4), 2.0);
  EXPECT_EQ(RoundToInt(-2.6), -3.0);
  EXPECT_EQ(RoundToInt(1e9 + 0.7), 1e9 + 1.0);
  EXPECT_EQ(RoundToInt(-0.2), 0.0);
}

}  // namespace
}  // namespace cairn::internal
