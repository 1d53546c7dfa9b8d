// The shape signature (seed 003 Sect. 2.3): orientation histograms, their circular alignment and
// the shape disparity's properties.
#include "cairn/loop_closure/shape_signature.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<Eigen::Vector2d> Rectangle(double length, double width, double angle) {
  const Eigen::Vector2d a(std::cos(angle), std::sin(angle)), b(-std::sin(angle), std::cos(angle));
  return {0.5 * (-length * a - width * b), 0.5 * (length * a - width * b),
          0.5 * (length * a + width * b), 0.5 * (-length * a + width * b)};
}

// The angle difference modulo `period`, in [0, period / 2].
double AngleDistance(double a, double b, double period) {
  const double d = std::fmod(std::abs(a - b), period);
  return std::min(d, period - d);
}

TEST(ShapeSignatureTest, HistogramHoldsTheEdgeLengthsByOrientation) {
  const ShapeHistogram h = EdgeOrientationHistogram(Rectangle(0.4, 0.2, 0.0), 36);
  double total = 0.0;
  for (double b : h.bins) total += b;
  EXPECT_NEAR(total, 1.2, 1e-9);  // the perimeter
  // Horizontal edges (0 rad) fall half into the first and half into the last bin (centres at
  // +-2.5 degrees); vertical ones into bins 17 and 18 (centres 87.5 and 92.5 degrees).
  EXPECT_NEAR(h.bins[0] + h.bins[35], 0.8, 1e-9);
  EXPECT_NEAR(h.bins[17] + h.bins[18], 0.4, 1e-9);
}

TEST(ShapeSignatureTest, RotatedRectangleCorrelatesAtItsRotation) {
  const ShapeHistogram a = EdgeOrientationHistogram(Rectangle(0.4, 0.2, 0.1), 36);
  for (double degrees : {-70.0, -33.0, 0.0, 12.0, 25.0, 47.5, 80.0}) {
    const double theta = degrees * kPi / 180.0;
    const ShapeHistogram b = EdgeOrientationHistogram(Rectangle(0.4, 0.2, 0.1 + theta), 36);
    const ShapeAlignment alignment = CompareShapes(a, b);
    EXPECT_LT(AngleDistance(alignment.rotation_rad, theta, kPi), 1.5 * kPi / 180.0) << degrees;
    EXPECT_LT(alignment.disparity, 0.15) << degrees;
  }
}

TEST(ShapeSignatureTest, EdgesLeftOutDoNotCount) {
  const std::vector<bool> include{true, false, true, false};
  const ShapeHistogram h = EdgeOrientationHistogram(Rectangle(0.4, 0.2, 0.0), 36, &include);
  EXPECT_NEAR(h.bins[17] + h.bins[18], 0.0, 1e-12);
  EXPECT_NEAR(h.bins[0] + h.bins[35], 0.8, 1e-9);
}

TEST(ShapeSignatureTest, DisparityIsZeroWithItselfSymmetricAndInUnitRange) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> length(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    ShapeHistogram a, b;
    for (int k = 0; k < 36; ++k) {
      a.bins.push_back(trial % 5 == 0 && k % 2 ? 0.0 : length(rng));
      b.bins.push_back(trial % 7 == 0 && k % 3 ? 0.0 : length(rng));
    }
    EXPECT_NEAR(CompareShapes(a, a).disparity, 0.0, 1e-6);
    const ShapeAlignment ab = CompareShapes(a, b), ba = CompareShapes(b, a);
    EXPECT_NEAR(ab.disparity, ba.disparity, 1e-12);
    EXPECT_GE(ab.disparity, 0.0);
    EXPECT_LE(ab.disparity, 1.0);
    EXPECT_LT(AngleDistance(ab.rotation_rad, -ba.rotation_rad, kPi), 1e-9);
  }
}

TEST(ShapeSignatureTest, DisjointOrEmptyHistogramsAreOneApart) {
  ShapeHistogram a, b, empty;
  a.bins.assign(8, 0.0);
  b.bins.assign(8, 0.0);
  empty.bins.assign(8, 0.0);
  a.bins[0] = 1.0;  // one orientation
  b.bins[0] = 1.0;  // that one and the orthogonal one: at the best shift ||a - b|| = 1 of
  b.bins[4] = 1.0;  // energy 1 + 2 (before the one-bin smoothing, which makes them overlap)
  EXPECT_DOUBLE_EQ(CompareShapes(a, empty).disparity, 1.0);
  EXPECT_DOUBLE_EQ(CompareShapes(empty, empty).disparity, 1.0);
  EXPECT_NEAR(CompareShapes(a, b).disparity, 1.0 / std::sqrt(3.0), 0.02);
}

TEST(ShapeSignatureTest, MismatchedSizesAreAnError) {
  ShapeHistogram a, b;
  a.bins.assign(8, 1.0);
  b.bins.assign(9, 1.0);
  EXPECT_THROW(CompareShapes(a, b), InputError);
  EXPECT_THROW(EdgeOrientationHistogram(Rectangle(1, 1, 0), 3), InputError);
}

}  // namespace
}  // namespace cairn
