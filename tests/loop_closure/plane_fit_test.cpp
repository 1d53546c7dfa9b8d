#include "cairn/loop_closure/plane_fit.h"

#include <random>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

TEST(PlaneFitTest, RecoversANoisyPlaneDespiteOutliers) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_real_distribution<double> spread(-0.5, 0.5);
  const Eigen::Vector3d normal = Eigen::Vector3d(0.2, -0.3, -1.0).normalized();
  const Eigen::Vector3d origin(0.1, 0.0, 2.0);
  const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 800; ++i)
    points.push_back(origin + spread(rng) * u + spread(rng) * v + noise(rng) * normal);
  for (int i = 0; i < 200; ++i)  // 20 % off the plane by 5-30 cm (another surface)
    points.push_back(origin + spread(rng) * u + spread(rng) * v +
                     (0.05 + 0.25 * (spread(rng) + 0.5)) * normal);
  const std::vector<double> sigmas(points.size(), 0.002);
  const PlaneFit fit = FitPlaneRobust(points, sigmas);
  ASSERT_TRUE(fit.valid);
  EXPECT_GT(std::abs(fit.normal.dot(normal)), std::cos(0.5 * 3.14159265 / 180.0));
  EXPECT_LT(std::abs(normal.dot(fit.centroid - origin)), 0.002);
  EXPECT_NEAR(fit.inlier_fraction, 0.8, 0.02);
  EXPECT_NEAR(fit.inlier_rms_m, 0.002, 0.0005);
}

TEST(PlaneFitTest, CollinearOrTooFewPointsAreNoPlane) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 10; ++i) line.emplace_back(0.1 * i, 0.0, 1.0);
  EXPECT_FALSE(FitPlaneRobust(line, std::vector<double>(10, 0.01)).valid);
  EXPECT_FALSE(FitPlaneRobust({{0, 0, 1}, {1, 0, 1}}, {0.01, 0.01}).valid);
  EXPECT_THROW(FitPlaneRobust(line, {0.01}), InputError);
}

}  // namespace
}  // namespace cairn
