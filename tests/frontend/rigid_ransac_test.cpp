#include "cairn/frontend/rigid_ransac.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

Eigen::Vector3d UniformInBox(std::mt19937& rng, double half_size) {
  std::uniform_real_distribution<double> u(-half_size, half_size);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}

Eigen::Vector3d Gaussian(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Eigen::Vector3d(n(rng), n(rng), n(rng));
}

// About 20 degrees and 0.3 m.
Pose3 TrueTransform() {
  return Pose3::FromRotationVector(20.0 * kDegToRad * Eigen::Vector3d(1, 2, 3).normalized(),
                                   Eigen::Vector3d(0.2, -0.15, 0.15));
}

double RotationErrorDeg(const Pose3& estimate, const Pose3& truth) {
  return (truth.inverse() * estimate).angle() / kDegToRad;
}

struct PairSet {
  std::vector<Eigen::Vector3d> a, b;
  std::vector<int> true_inliers;
};

// points_a = T_a_b * points_b + noise, except that outlier_fraction of the a's are random points.
PairSet MakePairs(const Pose3& T_a_b, int count, double outlier_fraction, double noise_m,
                  unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  PairSet pairs;
  for (int i = 0; i < count; ++i) {
    pairs.b.push_back(UniformInBox(rng, 0.5));
    if (coin(rng) < outlier_fraction) {
      pairs.a.push_back(UniformInBox(rng, 0.8));
    } else {
      pairs.a.push_back(T_a_b * pairs.b.back() + Gaussian(rng, noise_m));
      pairs.true_inliers.push_back(i);
    }
  }
  return pairs;
}

int SymmetricDifference(std::vector<int> x, std::vector<int> y) {
  std::sort(x.begin(), x.end());
  std::sort(y.begin(), y.end());
  std::vector<int> difference;
  std::set_symmetric_difference(x.begin(), x.end(), y.begin(), y.end(),
                                std::back_inserter(difference));
  return static_cast<int>(difference.size());
}

TEST(RigidRansac, ExactPairsGiveTheTransformThatMapsBIntoA) {
  const Pose3 T_a_b = TrueTransform();
  const PairSet pairs = MakePairs(T_a_b, 20, 0.0, 0.0, 3);
  const RigidRansacResult result = EstimateRigidTransformRansac(pairs.a, pairs.b);
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_LT(RotationErrorDeg(result.T_a_b, T_a_b), 1e-5);
  EXPECT_LT((result.T_a_b.translation - T_a_b.translation).norm(), 1e-9);
  EXPECT_EQ(result.inliers.size(), 20u);
  EXPECT_LT(result.inlier_rmse_m, 1e-9);
}

TEST(RigidRansac, RecoversTransformFromHalfOutliers) {
  const Pose3 T_a_b = TrueTransform();
  const PairSet pairs = MakePairs(T_a_b, 200, 0.5, 0.002, 7);
  ASSERT_GT(pairs.true_inliers.size(), 80u);
  ASSERT_LT(pairs.true_inliers.size(), 120u);

  const RigidRansacResult result = EstimateRigidTransformRansac(pairs.a, pairs.b);
  ASSERT_TRUE(result.converged()) << result.message;
  const double rotation_error_deg = RotationErrorDeg(result.T_a_b, T_a_b);
  const double translation_error_m = (result.T_a_b.translation - T_a_b.translation).norm();
  EXPECT_LT(rotation_error_deg, 0.2);
  EXPECT_LT(translation_error_m, 0.003);
  // 2 mm per axis: inlier distances are ~3.5 mm, far inside the 2 cm threshold, and a random
  // outlier lands within 2 cm of its true partner with probability ~1e-4.
  EXPECT_LE(SymmetricDifference(result.inliers, pairs.true_inliers), 2);
  EXPECT_GT(result.inlier_rmse_m, 0.002);
  EXPECT_LT(result.inlier_rmse_m, 0.005);
  EXPECT_GT(result.iterations, 0);
  RecordProperty("rotation_error_deg", std::to_string(rotation_error_deg));
  RecordProperty("translation_error_mm", std::to_string(1e3 * translation_error_m));
  std::printf(
      "[ RigidRansac ] rotation error %.4f deg, translation error %.3f mm, %zu inliers "
      "(%zu true), %d iterations, rmse %.2f mm\n",
      rotation_error_deg, 1e3 * translation_error_m, result.inliers.size(),
      pairs.true_inliers.size(), result.iterations, 1e3 * result.inlier_rmse_m);
}

TEST(RigidRansac, SameSeedGivesTheSameResult) {
  const PairSet pairs = MakePairs(TrueTransform(), 200, 0.6, 0.002, 11);
  RigidRansacOptions options;
  options.random_seed = 99;
  const RigidRansacResult first = EstimateRigidTransformRansac(pairs.a, pairs.b, options);
  const RigidRansacResult second = EstimateRigidTransformRansac(pairs.a, pairs.b, options);
  ASSERT_TRUE(first.converged()) << first.message;
  EXPECT_EQ(first.inliers, second.inliers);
  EXPECT_EQ(first.iterations, second.iterations);
  EXPECT_EQ(first.T_a_b.matrix(), second.T_a_b.matrix());
}

TEST(RigidRansac, TooFewPairsFail) {
  const std::vector<Eigen::Vector3d> a = {{0, 0, 0}, {1, 0, 0}};
  RigidRansacResult result;
  ASSERT_NO_THROW(result = EstimateRigidTransformRansac(a, a));
  EXPECT_FALSE(result.converged());
  EXPECT_EQ(result.message, "2 pairs, need at least 3 non-collinear");
  EXPECT_FALSE(EstimateRigidTransformRansac({}, {}).converged());
}

TEST(RigidRansac, CollinearPointsFail) {
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 50; ++i) line.push_back(Eigen::Vector3d(1, 2, 3) * (0.02 * i));
  const Pose3 T_a_b = TrueTransform();
  std::vector<Eigen::Vector3d> moved;
  for (const auto& p : line) moved.push_back(T_a_b * p);
  RigidRansacResult result;
  ASSERT_NO_THROW(result = EstimateRigidTransformRansac(moved, line));
  EXPECT_FALSE(result.converged());
  EXPECT_NE(result.message.find("collinear"), std::string::npos) << result.message;

  // A noisy line passes the exact test but its inliers do not spread off the line.
  std::mt19937 rng(5);
  std::vector<Eigen::Vector3d> noisy_line = line, noisy_moved = moved;
  for (auto& p : noisy_line) p += Gaussian(rng, 0.001);
  for (auto& p : noisy_moved) p += Gaussian(rng, 0.001);
  ASSERT_NO_THROW(result = EstimateRigidTransformRansac(noisy_moved, noisy_line));
  EXPECT_FALSE(result.converged());
  EXPECT_NE(result.message.find("collinear"), std::string::npos) << result.message;
}

TEST(RigidRansac, IdenticalPointsFail) {
  const std::vector<Eigen::Vector3d> same(10, Eigen::Vector3d(0.1, 0.2, 0.3));
  RigidRansacResult result;
  ASSERT_NO_THROW(result = EstimateRigidTransformRansac(same, same));
  EXPECT_FALSE(result.converged());
  EXPECT_NE(result.message.find("identical"), std::string::npos) << result.message;
}

TEST(RigidRansac, NonFinitePointsFail) {
  PairSet pairs = MakePairs(TrueTransform(), 30, 0.0, 0.0, 13);
  pairs.b[17].y() = std::numeric_limits<double>::quiet_NaN();
  RigidRansacResult result;
  ASSERT_NO_THROW(result = EstimateRigidTransformRansac(pairs.a, pairs.b));
  EXPECT_FALSE(result.converged());
  EXPECT_EQ(result.message, "pair 17 has a non-finite point");
  pairs.b[17].y() = 0.0;
  pairs.a[3].x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(EstimateRigidTransformRansac(pairs.a, pairs.b).converged());
}

TEST(RigidRansac, UnrelatedPairsReportTooFewInliers) {
  std::mt19937 rng(17);
  std::vector<Eigen::Vector3d> a, b;
  for (int i = 0; i < 100; ++i) {
    a.push_back(UniformInBox(rng, 1.0));
    b.push_back(UniformInBox(rng, 1.0));
  }
  RigidRansacOptions options;
  options.inlier_threshold_m = 0.005;
  RigidRansacResult result;
  ASSERT_NO_THROW(result = EstimateRigidTransformRansac(a, b, options));
  EXPECT_FALSE(result.converged());
  EXPECT_NE(result.message.find("too few inliers"), std::string::npos) << result.message;
}

TEST(RigidRansac, SizeMismatchAndBadOptionsThrow) {
  const std::vector<Eigen::Vector3d> three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(EstimateRigidTransformRansac(three, two), InputError);
  RigidRansacOptions bad;
  bad.inlier_threshold_m = 0.0;
  EXPECT_THROW(EstimateRigidTransformRansac(three, three, bad), InputError);
  bad = RigidRansacOptions();
  bad.probability = 1.0;
  EXPECT_THROW(EstimateRigidTransformRansac(three, three, bad), InputError);
}

}  // namespace
}  // namespace cairn
