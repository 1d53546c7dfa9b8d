// The reprojection refinement (reprojection_refinement.h) on synthetic keypoint pairs with a known
// motion: exact pixels, depth noise, outliers, a prior and degenerate input.
#include "cairn/frontend/reprojection_refinement.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "cairn/frontend/rigid_ransac.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

constexpr double kFocal = 525.0;
constexpr double kDegree = M_PI / 180.0;

// The camera-b pose in camera a: a hand-held step (2 degrees about a tilted axis, 2 cm).
Pose3 TrueMotion() {
  return Pose3::FromRotationVector(Eigen::Vector3d(0.3, -0.8, 0.5).normalized() * 2.0 * kDegree,
                                   Eigen::Vector3d(0.02, -0.005, 0.01));
}

// n points 0.8-3 m in front of camera a inside its 640 x 480 view, seen from both cameras.
ReprojectionPairs Pairs(int n, const Pose3& T_a_b, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-250.0, 250.0), v(-190.0, 190.0), z(0.8, 3.0);
  ReprojectionPairs pairs;
  pairs.focal_x = pairs.focal_y = kFocal;
  const Pose3 T_b_a = T_a_b.inverse();
  for (int i = 0; i < n; ++i) {
    const double depth = z(rng);
    const Eigen::Vector3d p_a(u(rng) / kFocal * depth, v(rng) / kFocal * depth, depth);
    pairs.points_a.push_back(p_a);
    pairs.points_b.push_back(T_b_a * p_a);
  }
  return pairs;
}

// Moves each point along its own ray by Kinect-type depth noise (sigma 1.425e-3 z^2 m, 3 sigma
// clipped): the bearing, the pixel, stays exact.
void AddDepthNoise(std::vector<Eigen::Vector3d>* points, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (Eigen::Vector3d& p : *points) {
    const double sigma = 1.425e-3 * p.z() * p.z();
    const double dz = sigma * std::max(-3.0, std::min(3.0, unit(rng)));
    p *= (p.z() + dz) / p.z();
  }
}

double RotationErrorDeg(const Pose3& estimate, const Pose3& truth) {
  return (truth.inverse() * estimate).angle() / kDegree;
}

double TranslationErrorM(const Pose3& estimate, const Pose3& truth) {
  return (truth.inverse() * estimate).translation.norm();
}

const Eigen::Matrix<double, 6, 6> kNoPrior = Eigen::Matrix<double, 6, 6>::Zero();

TEST(RefineByReprojection, RecoversTheMotionFromExactPixels) {
  const Pose3 truth = TrueMotion();
  const ReprojectionPairs pairs = Pairs(200, truth);
  const Pose3 guess =
      truth * Pose3::FromRotationVector(Eigen::Vector3d(0.0, 1.0, 0.0) * 1.5 * kDegree,
                                        Eigen::Vector3d(-0.03, 0.02, 0.01));
  const ReprojectionRefinementResult r = RefineByReprojection(pairs, guess, kNoPrior);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(RotationErrorDeg(r.T_a_b, truth), 1e-6);
  EXPECT_LT(TranslationErrorM(r.T_a_b, truth), 1e-7);
  EXPECT_LT(r.rms_px, 1e-6);
  EXPECT_EQ(r.pairs, 200);
  // The information is symmetric positive definite (every direction observed).
  EXPECT_TRUE(r.information.isApprox(r.information.transpose()));
  using Solver = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>;
  EXPECT_GT(Solver(r.information).eigenvalues().minCoeff(), 0.0);
}

// Depth noise moves 3D points along their rays; a 3D-3D fit takes it into the rotation, the
// pixels do not. With the 3D fit's pose as the guess and no prior, the rotation error falls below
// a fifth of the 3D fit's and below 0.05 degrees.
TEST(RefineByReprojection, PinsTheRotationThatDepthNoiseLeavesLooseInA3dFit) {
  const Pose3 truth = TrueMotion();
  ReprojectionPairs pairs = Pairs(150, truth);
  AddDepthNoise(&pairs.points_a, 11);
  AddDepthNoise(&pairs.points_b, 12);
  RigidRansacOptions ransac;
  ransac.inlier_threshold_m = 0.05;  // every pair is an inlier: the plain 3D fit
  const RigidRansacResult fit3d =
      EstimateRigidTransformRansac(pairs.points_a, pairs.points_b, ransac);
  ASSERT_TRUE(fit3d.converged()) << fit3d.message;
  const ReprojectionRefinementResult r = RefineByReprojection(pairs, fit3d.T_a_b, kNoPrior);
  ASSERT_TRUE(r.converged) << r.message;
  const double error_3d = RotationErrorDeg(fit3d.T_a_b, truth);
  const double error = RotationErrorDeg(r.T_a_b, truth);
  EXPECT_LT(error, 0.05) << "3D fit " << error_3d << " deg";
  EXPECT_LT(error, 0.2 * error_3d) << "3D fit " << error_3d << " deg";
}

// A tenth of the pairs 15-40 px off in view a (wrong matches within RANSAC's 3D threshold): the
// Huber weights keep the rotation within 0.05 degrees.
TEST(RefineByReprojection, HuberWeightsKeepOutliersFromPullingThePose) {
  const Pose3 truth = TrueMotion();
  ReprojectionPairs pairs = Pairs(200, truth);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> offset(15.0, 40.0);
  for (std::size_t i = 0; i < pairs.points_a.size(); i += 10) {
    Eigen::Vector3d& p = pairs.points_a[i];
    p.x() += offset(rng) / kFocal * p.z();
    p.y() -= offset(rng) / kFocal * p.z();
  }
  const ReprojectionRefinementResult r = RefineByReprojection(pairs, Pose3::Identity(), kNoPrior);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(RotationErrorDeg(r.T_a_b, truth), 0.05);
  EXPECT_LT(TranslationErrorM(r.T_a_b, truth), 0.005);
}

// The prior weighs against the pixels: a prior far stronger than the pairs keeps the guess, a
// zero prior leaves the pixels alone, and the result's information includes the prior's.
TEST(RefineByReprojection, PriorPullsTowardsTheGuessByItsInformation) {
  const Pose3 truth = TrueMotion();
  const ReprojectionPairs pairs = Pairs(100, truth);
  const Pose3 guess =
      truth * Pose3::FromRotationVector(Eigen::Vector3d(1.0, 0.0, 0.0) * 0.5 * kDegree,
                                        Eigen::Vector3d(0.005, 0.0, 0.0));
  const Eigen::Matrix<double, 6, 6> strong = 1e14 * Eigen::Matrix<double, 6, 6>::Identity();
  const ReprojectionRefinementResult held = RefineByReprojection(pairs, guess, strong);
  ASSERT_TRUE(held.converged) << held.message;
  EXPECT_LT(RotationErrorDeg(held.T_a_b, guess), 1e-4);
  EXPECT_LT(TranslationErrorM(held.T_a_b, guess), 1e-6);
  EXPECT_GE((held.information - strong).diagonal().minCoeff(), 0.0);
  const ReprojectionRefinementResult free = RefineByReprojection(pairs, guess, kNoPrior);
  ASSERT_TRUE(free.converged) << free.message;
  EXPECT_LT(RotationErrorDeg(free.T_a_b, truth), 1e-6);
}

// Pairs behind either camera are skipped; with fewer usable pairs than min_pairs the refinement
// reports it and returns the guess.
TEST(RefineByReprojection, TooFewPairsInFrontOfTheCamerasReportNotConverged) {
  const Pose3 truth = TrueMotion();
  ReprojectionPairs pairs = Pairs(8, truth);
  for (int i = 0; i < 4; ++i) pairs.points_b[static_cast<std::size_t>(i)].z() = -1.0;
  const Pose3 guess = Pose3::FromRotationVector(Eigen::Vector3d(0.0, 0.0, 0.01), {});
  const ReprojectionRefinementResult r = RefineByReprojection(pairs, guess, kNoPrior);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("4 pairs"), std::string::npos) << r.message;
  EXPECT_LT(RotationErrorDeg(r.T_a_b, guess), 1e-12);
}

TEST(RefineByReprojection, BadInputThrowsInputErrorNamingIt) {
  ReprojectionPairs pairs = Pairs(10, TrueMotion());
  pairs.points_b.pop_back();
  EXPECT_THROW(RefineByReprojection(pairs, Pose3::Identity(), kNoPrior), InputError);
  pairs = Pairs(10, TrueMotion());
  pairs.keypoint_scale.assign(10, 1.0);
  pairs.keypoint_scale[3] = 0.0;
  EXPECT_THROW(RefineByReprojection(pairs, Pose3::Identity(), kNoPrior), InputError);
  pairs.keypoint_scale.clear();
  pairs.focal_x = 0.0;
  EXPECT_THROW(RefineByReprojection(pairs, Pose3::Identity(), kNoPrior), InputError);
  pairs.focal_x = kFocal;
  ReprojectionRefinementOptions options;
  options.huber_k = 0.0;
  try {
    RefineByReprojection(pairs, Pose3::Identity(), kNoPrior, options);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("huber_k"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cairn
