// Face colours: sRGB to CIELab against published conversions, and the colour disparities.
#include "cairn/loop_closure/colour.h"

#include <random>

#include <gtest/gtest.h>

namespace cairn {
namespace {

TEST(ColourTest, SrgbToLabMatchesKnownConversions) {
  // sRGB (D65) -> CIELab, from the standard formulas (e.g. Lindbloom's calculator), to 0.5 units
  // (OpenCV's matrix and rounding differ from them in the second decimal).
  struct Case {
    Eigen::Vector3d rgb, lab;
  };
  const Case cases[] = {
      {{1, 1, 1}, {100.0, 0.0, 0.0}},       {{0, 0, 0}, {0.0, 0.0, 0.0}},
      {{1, 0, 0}, {53.24, 80.09, 67.20}},   {{0, 1, 0}, {87.73, -86.18, 83.18}},
      {{0, 0, 1}, {32.30, 79.19, -107.86}}, {{0.5, 0.5, 0.5}, {53.39, 0.0, 0.0}},
  };
  for (const Case& c : cases) {
    const Eigen::Vector3d lab = SrgbToLab(c.rgb);
    EXPECT_NEAR(lab.x(), c.lab.x(), 0.5) << c.rgb.transpose();
    EXPECT_NEAR(lab.y(), c.lab.y(), 0.5) << c.rgb.transpose();
    EXPECT_NEAR(lab.z(), c.lab.z(), 0.5) << c.rgb.transpose();
  }
}

TEST(ColourTest, DisparitiesAreZeroWithThemselvesSymmetricAndInUnitRange) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> channel(0.0, 1.0);
  for (ColourMetric metric : {ColourMetric::kRgb, ColourMetric::kLab}) {
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d a(channel(rng), channel(rng), channel(rng));
      const Eigen::Vector3d b(channel(rng), channel(rng), channel(rng));
      EXPECT_DOUBLE_EQ(ColourDisparity(a, a, metric), 0.0);
      EXPECT_DOUBLE_EQ(ColourDisparity(a, b, metric), ColourDisparity(b, a, metric));
      EXPECT_GE(ColourDisparity(a, b, metric), 0.0);
      EXPECT_LE(ColourDisparity(a, b, metric), 1.0);
    }
    EXPECT_NEAR(ColourDisparity({0, 0, 0}, {1, 1, 1}, metric), 1.0, 1e-3) << ToString(metric);
  }
}

TEST(ColourTest, MetricNamesRoundTrip) {
  for (ColourMetric m : {ColourMetric::kRgb, ColourMetric::kLab})
    EXPECT_EQ(ColourMetricFromString(ToString(m)), m);
  EXPECT_FALSE(ColourMetricFromString("hsv").has_value());
}

}  // namespace
}  // namespace cairn
