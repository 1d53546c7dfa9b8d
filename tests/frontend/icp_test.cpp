#include "cairn/frontend/icp.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

constexpr double kDegToRad = M_PI / 180.0;

Eigen::Vector3d Gaussian(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Eigen::Vector3d(n(rng), n(rng), n(rng));
}

// Inside corner of a box, in the target frame: the faces x = 0, y = 0 and z = 0 of [0, L]^3,
// moved 1 m in front of the target origin. Three orthogonal planes constrain all 6 DoF.
std::vector<Eigen::Vector3d> SampleBoxCorner(int count, double noise_m, std::mt19937& rng) {
  constexpr double kSide = 0.6;
  const Eigen::Vector3d offset(-0.3, -0.3, 1.0);
  std::uniform_real_distribution<double> u(0.0, kSide);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    p(i % 3) = 0.0;
    points.push_back(p + offset + Gaussian(rng, noise_m));
  }
  return points;
}

// The plane z = 1 of the target frame, 1 m x 1 m.
std::vector<Eigen::Vector3d> SamplePlane(int count, double noise_m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i)
    points.push_back(Eigen::Vector3d(u(rng), u(rng), 1.0) + Gaussian(rng, noise_m));
  return points;
}

std::vector<Eigen::Vector3d> Transform(const Pose3& T_b_a,
                                       const std::vector<Eigen::Vector3d>& p_a) {
  std::vector<Eigen::Vector3d> p_b;
  for (const auto& p : p_a) p_b.push_back(T_b_a * p);
  return p_b;
}

Pose3 TrueTargetSource() {
  return Pose3::FromRotationVector(10.0 * kDegToRad * Eigen::Vector3d(0.3, -1.0, 0.5).normalized(),
                                   Eigen::Vector3d(0.05, -0.1, 0.08));
}

// The truth moved by about 3 degrees and 3 cm.
Pose3 PerturbedGuess(const Pose3& T_target_source) {
  return Pose3::FromRotationVector(3.0 * kDegToRad * Eigen::Vector3d(1.0, 1.0, -0.5).normalized(),
                                   Eigen::Vector3d(0.02, -0.015, 0.015)) *
         T_target_source;
}

Eigen::Vector3d RotationVector(const Eigen::Quaterniond& q) {
  const double s = q.w() < 0.0 ? -1.0 : 1.0;
  const double vec_norm = q.vec().norm();
  if (vec_norm < 1e-12) return 2.0 * s * q.vec();
  return 2.0 * std::atan2(vec_norm, s * q.w()) * s * q.vec() / vec_norm;
}

// [dt, omega] of T_true^-1 * T_estimate: the right-perturbation tangent the information is for.
Vector6d RightTangentError(const Pose3& estimate, const Pose3& truth) {
  const Pose3 delta = truth.inverse() * estimate;
  Vector6d e;
  e << delta.translation, RotationVector(delta.rotation);
  return e;
}

struct Scene {
  std::vector<Eigen::Vector3d> source, target;
};

Scene MakeBoxScene(const Pose3& T_target_source, int source_count, int target_count, double noise_m,
                   unsigned seed) {
  std::mt19937 rng(seed);
  Scene scene;
  scene.target = SampleBoxCorner(target_count, noise_m, rng);
  scene.source = Transform(T_target_source.inverse(), SampleBoxCorner(source_count, noise_m, rng));
  return scene;
}

bool IsSymmetricPsd(const Matrix6d& m) {
  if (!m.isApprox(m.transpose(), 1e-12)) return false;
  return Eigen::SelfAdjointEigenSolver<Matrix6d>(m).eigenvalues()(0) >=
         -1e-9 * m.diagonal().maxCoeff();
}

TEST(Icp, ConvergesOnBoxCornerFromPerturbedStart) {
  const Pose3 T_target_source = TrueTargetSource();
  const Scene scene = MakeBoxScene(T_target_source, 2000, 20000, 0.001, 1);
  const IcpResult result =
      AlignPointToPlane(scene.source, scene.target, PerturbedGuess(T_target_source));
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_FALSE(result.degenerate);
  const double translation_error_m =
      (result.T_target_source.translation - T_target_source.translation).norm();
  const double rotation_error_deg =
      (T_target_source.inverse() * result.T_target_source).angle() / kDegToRad;
  EXPECT_LT(translation_error_m, 0.001);
  EXPECT_LT(rotation_error_deg, 0.05);
  EXPECT_GT(result.correspondences, 1500);
  // Point-to-plane residual of two 1 mm clouds: about sqrt(2) mm.
  EXPECT_GT(result.rmse_m, 0.0008);
  EXPECT_LT(result.rmse_m, 0.002);
  EXPECT_TRUE(IsSymmetricPsd(result.information));
  // Each face constrains one translation and two rotations: all six directions well above zero.
  EXPECT_GT(result.normalized_eigenvalues(0), 0.1 * result.normalized_eigenvalues(5));
  std::printf("[ Icp ] box corner: unit-free eigenvalues %.3g .. %.3g\n",
              result.normalized_eigenvalues(0), result.normalized_eigenvalues(5));
  std::printf(
      "[ Icp ] box corner: translation error %.4f mm, rotation error %.5f deg, "
      "%d iterations, %d correspondences, rmse %.3f mm\n",
      1e3 * translation_error_m, rotation_error_deg, result.iterations, result.correspondences,
      1e3 * result.rmse_m);
}

TEST(Icp, SinglePlaneIsDegenerate) {
  const Pose3 T_target_source = TrueTargetSource();
  std::mt19937 rng(2);
  const std::vector<Eigen::Vector3d> target = SamplePlane(20000, 0.001, rng);
  const std::vector<Eigen::Vector3d> source =
      Transform(T_target_source.inverse(), SamplePlane(2000, 0.001, rng));
  const IcpResult result = AlignPointToPlane(source, target, PerturbedGuess(T_target_source));
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_TRUE(result.degenerate);
  // Three unconstrained directions (what is left is the normals' noise) and three constrained ones.
  const Vector6d& eigenvalues = result.normalized_eigenvalues;
  EXPECT_LT(eigenvalues(2), 0.5 * IcpOptions().degeneracy_ratio * eigenvalues(5));
  EXPECT_GT(eigenvalues(3), 0.2 * eigenvalues(5));

  // In the source-frame tangent, the plane's in-plane translations and the rotation about its
  // normal get no information; the motion along the normal and the tilts do.
  const Eigen::Matrix3d R_source_target = result.T_target_source.rotation_matrix().transpose();
  auto information_along = [&](const Eigen::Vector3d& dt, const Eigen::Vector3d& omega) {
    Vector6d v;
    v << dt, omega;
    return v.dot(result.information * v);
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Eigen::Vector3d x_source = R_source_target * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y_source = R_source_target * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d normal_source = R_source_target * Eigen::Vector3d::UnitZ();
  const double along_normal = information_along(normal_source, zero);
  EXPECT_NEAR(along_normal, 2000 / std::pow(IcpOptions().min_sigma_m, 2), 0.02 * along_normal);
  // Rotation about the plane's point nearest the source origin, so that it does not move the plane.
  const Eigen::Vector3d foot_source = result.T_target_source.inverse() * Eigen::Vector3d(0, 0, 1);
  // Not exactly zero: the constrained directions are tilted by the normals' noise.
  EXPECT_LT(information_along(x_source, zero), 1e-4 * along_normal);
  EXPECT_LT(information_along(y_source, zero), 1e-4 * along_normal);
  EXPECT_LT(information_along(-normal_source.cross(foot_source), normal_source),
            1e-4 * along_normal);
  EXPECT_GT(information_along(zero, x_source), 1e-3 * along_normal);
  EXPECT_TRUE(IsSymmetricPsd(result.information));
  // The weakest direction lies in the open subspace: no motion along the normal, no tilt.
  const Vector6d& weakest = result.weakest_direction;
  EXPECT_NEAR(weakest.norm(), 1.0, 1e-9);
  EXPECT_LT(std::abs(weakest.head<3>().dot(normal_source)), 0.05);
  EXPECT_LT(std::abs(weakest.tail<3>().dot(x_source)), 0.05);
  EXPECT_LT(std::abs(weakest.tail<3>().dot(y_source)), 0.05);
  const std::string direction = DescribeDirection(weakest);
  EXPECT_TRUE(direction.rfind("translation along (", 0) == 0 ||
              direction.rfind("rotation about (", 0) == 0)
      << direction;

  // What the plane does constrain is recovered: the source points lie on z = 1.
  double sum_sq = 0.0;
  for (const auto& p : source) sum_sq += std::pow((result.T_target_source * p).z() - 1.0, 2);
  EXPECT_LT(std::sqrt(sum_sq / static_cast<double>(source.size())), 0.0015);
  std::printf("[ Icp ] plane: unit-free eigenvalues %.3g %.3g %.3g | %.3g %.3g %.3g\n",
              eigenvalues(0), eigenvalues(1), eigenvalues(2), eigenvalues(3), eigenvalues(4),
              eigenvalues(5));
}

// Without noise the normals are exact and J^T J itself has three zero eigenvalues.
TEST(Icp, DescribeDirectionNamesTheLargerPart) {
  Vector6d translation_x;
  translation_x << -0.9, 0.1, 0.0, 0.0, 0.0, 0.1;
  EXPECT_EQ(DescribeDirection(translation_x), "translation along (0.99, -0.11, 0.00)");
  Vector6d rotation_z;
  rotation_z << 0.0, 0.1, 0.0, 0.0, 0.0, 0.99;
  EXPECT_EQ(DescribeDirection(rotation_z), "rotation about (0.00, 0.00, 1.00)");
}

TEST(Icp, NoiseFreePlaneHasAZeroHessianInPlane) {
  std::mt19937 rng(8);
  const std::vector<Eigen::Vector3d> target = SamplePlane(5000, 0.0, rng);
  const std::vector<Eigen::Vector3d> source = SamplePlane(1000, 0.0, rng);
  const Pose3 guess = Pose3::FromRotationVector(Eigen::Vector3d(0.01, -0.02, 0.03),
                                                Eigen::Vector3d(0.01, 0.02, 0.01));
  const IcpResult result = AlignPointToPlane(source, target, guess);
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_TRUE(result.degenerate);
  EXPECT_LT(result.hessian_eigenvalues(2), 1e-9 * result.hessian_eigenvalues(5));
  EXPECT_GT(result.hessian_eigenvalues(3), 1e-2 * result.hessian_eigenvalues(5));
  EXPECT_LT(result.rmse_m, 1e-6);
  // The unconstrained motion stayed at the guess: in-plane translation and the yaw are unchanged.
  const Pose3 moved = guess.inverse() * result.T_target_source;
  EXPECT_LT(std::abs(RotationVector(moved.rotation).z()), 1e-6);
}

// The inverse of the information is the covariance of the estimate: compare it with the spread of
// the estimates over independent noise draws of both clouds.
TEST(Icp, InformationMatchesMonteCarloSpread) {
  const Pose3 T_target_source = TrueTargetSource();
  IcpOptions options;
  options.min_sigma_m = 1e-6;  // sigma from the residuals alone
  constexpr int kDraws = 100;
  constexpr double kNoise = 0.002;
  Matrix6d empirical_covariance = Matrix6d::Zero();
  Matrix6d predicted_covariance = Matrix6d::Zero();
  double mahalanobis_sum = 0.0;
  for (int draw = 0; draw < kDraws; ++draw) {
    const Scene scene = MakeBoxScene(T_target_source, 1000, 6000, kNoise, 100 + draw);
    const IcpResult result =
        AlignPointToPlane(scene.source, scene.target, PerturbedGuess(T_target_source), options);
    ASSERT_TRUE(result.converged()) << result.message;
    const Vector6d e = RightTangentError(result.T_target_source, T_target_source);
    empirical_covariance += e * e.transpose() / kDraws;
    predicted_covariance += result.information.inverse() / kDraws;
    mahalanobis_sum += e.dot(result.information * e);
  }
  for (int i = 0; i < 6; ++i) {
    const double ratio = empirical_covariance(i, i) / predicted_covariance(i, i);
    EXPECT_GT(ratio, 0.5) << "tangent " << i;
    EXPECT_LT(ratio, 2.0) << "tangent " << i;
    std::printf("[ Icp ] tangent %d: empirical sd %.4g, predicted sd %.4g, variance ratio %.2f\n",
                i, std::sqrt(empirical_covariance(i, i)), std::sqrt(predicted_covariance(i, i)),
                ratio);
  }
  // E[e^T Omega e] = 6 for a consistent information.
  const double mean_mahalanobis = mahalanobis_sum / kDraws;
  EXPECT_GT(mean_mahalanobis, 3.0);
  EXPECT_LT(mean_mahalanobis, 12.0);
  std::printf("[ Icp ] mean e^T Omega e = %.2f (6 expected)\n", mean_mahalanobis);
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// The tangent is the right perturbation T * Pose3(Exp(omega), dt), the backend's edge error
// Z^-1 * (X_target^-1 X_source): moving the source frame by S (T' = T S) must then transform the
// information with S's adjoint, Omega' = Ad^T Omega Ad, Ad = [R_S, [t_S]x R_S; 0, R_S], because
// T S Exp(d') = T Exp(Ad d') S. (A left perturbation would leave it unchanged.)
TEST(Icp, InformationIsForTheRightPerturbation) {
  const Pose3 T_target_source = TrueTargetSource();
  const Scene scene = MakeBoxScene(T_target_source, 1000, 6000, 0.001, 9);
  const Pose3 T_source_moved =
      Pose3::FromRotationVector(Eigen::Vector3d(0.4, -0.3, 0.8), Eigen::Vector3d(0.3, 0.5, -0.2));
  const std::vector<Eigen::Vector3d> moved = Transform(T_source_moved.inverse(), scene.source);
  const IcpResult original = AlignPointToPlane(scene.source, scene.target, T_target_source);
  const IcpResult in_moved =
      AlignPointToPlane(moved, scene.target, T_target_source * T_source_moved);
  ASSERT_TRUE(original.converged() && in_moved.converged());
  ASSERT_EQ(original.correspondences, in_moved.correspondences);
  const Eigen::Matrix3d R = T_source_moved.rotation_matrix();
  Matrix6d adjoint = Matrix6d::Zero();
  adjoint.topLeftCorner<3, 3>() = R;
  adjoint.topRightCorner<3, 3>() = Skew(T_source_moved.translation) * R;
  adjoint.bottomRightCorner<3, 3>() = R;
  const Matrix6d expected = adjoint.transpose() * original.information * adjoint;
  EXPECT_TRUE(in_moved.information.isApprox(expected, 1e-6)) << in_moved.information << "\nvs\n"
                                                             << expected;
  EXPECT_FALSE(in_moved.information.isApprox(original.information, 1e-2));
}

TEST(Icp, InformationScalesWithInverseSigmaSquared) {
  const Pose3 T_target_source = TrueTargetSource();
  const Scene scene = MakeBoxScene(T_target_source, 1000, 6000, 0.0005, 3);
  IcpOptions floor_2mm;  // rmse ~0.7 mm is below the 2 mm floor
  IcpOptions from_residuals;
  from_residuals.min_sigma_m = 1e-6;
  const IcpResult floored =
      AlignPointToPlane(scene.source, scene.target, T_target_source, floor_2mm);
  const IcpResult measured =
      AlignPointToPlane(scene.source, scene.target, T_target_source, from_residuals);
  ASSERT_TRUE(floored.converged() && measured.converged());
  ASSERT_LT(floored.rmse_m, floor_2mm.min_sigma_m);
  EXPECT_TRUE(IsSymmetricPsd(floored.information));
  const Matrix6d hessian = floored.information * std::pow(floor_2mm.min_sigma_m, 2);
  const Vector6d eigenvalues = Eigen::SelfAdjointEigenSolver<Matrix6d>(hessian).eigenvalues();
  EXPECT_TRUE(eigenvalues.isApprox(floored.hessian_eigenvalues, 1e-9));
  const double sigma_ratio_sq = std::pow(floor_2mm.min_sigma_m / measured.rmse_m, 2);
  EXPECT_TRUE(measured.information.isApprox(floored.information * sigma_ratio_sq, 1e-6));
}

TEST(Icp, EmptyCloudsDoNotConverge) {
  const std::vector<Eigen::Vector3d> empty;
  std::mt19937 rng(4);
  const std::vector<Eigen::Vector3d> cloud = SampleBoxCorner(500, 0.001, rng);
  for (const auto& [source, target] :
       {std::make_pair(&empty, &cloud), std::make_pair(&cloud, &empty),
        std::make_pair(&empty, &empty)}) {
    IcpResult result;
    ASSERT_NO_THROW(result = AlignPointToPlane(*source, *target, Pose3::Identity()));
    EXPECT_FALSE(result.converged());
    EXPECT_FALSE(result.message.empty());
    EXPECT_EQ(result.correspondences, 0);
  }
  const std::vector<Eigen::Vector3d> nans(10, Eigen::Vector3d::Constant(std::nan("")));
  const IcpResult result = AlignPointToPlane(nans, cloud, Pose3::Identity());
  EXPECT_FALSE(result.converged());
  EXPECT_EQ(result.message, "source cloud has no finite points");
}

TEST(Icp, NonFinitePointsAreSkipped) {
  const Pose3 T_target_source = TrueTargetSource();
  const Scene clean = MakeBoxScene(T_target_source, 1000, 6000, 0.001, 5);
  Scene with_holes;
  for (size_t i = 0; i < clean.source.size(); ++i) {
    if (i % 20 == 0) with_holes.source.push_back(Eigen::Vector3d(std::nan(""), 0.0, 0.0));
    with_holes.source.push_back(clean.source[i]);
  }
  for (size_t i = 0; i < clean.target.size(); ++i) {
    if (i % 100 == 0)
      with_holes.target.push_back(
          Eigen::Vector3d(0.0, 0.0, std::numeric_limits<double>::infinity()));
    with_holes.target.push_back(clean.target[i]);
  }
  const Pose3 guess = PerturbedGuess(T_target_source);
  const IcpResult expected = AlignPointToPlane(clean.source, clean.target, guess);
  const IcpResult result = AlignPointToPlane(with_holes.source, with_holes.target, guess);
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_EQ(result.T_target_source.matrix(), expected.T_target_source.matrix());
  EXPECT_EQ(result.correspondences, expected.correspondences);
}

TEST(Icp, GuessOutsideTheAssociationDistanceFails) {
  const Pose3 T_target_source = TrueTargetSource();
  const Scene scene = MakeBoxScene(T_target_source, 1000, 6000, 0.001, 6);
  const Pose3 far_away =
      Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 5.0)) * T_target_source;
  IcpResult result;
  ASSERT_NO_THROW(result = AlignPointToPlane(scene.source, scene.target, far_away));
  EXPECT_FALSE(result.converged());
  EXPECT_NE(result.message.find("correspondences"), std::string::npos) << result.message;
}

// Everything the two calls report, to `tolerance` (1e-9 of the information's scale).
void ExpectSameResult(const IcpResult& actual, const IcpResult& expected, double tolerance) {
  EXPECT_EQ(actual.converged(), expected.converged());
  EXPECT_EQ(actual.iterations, expected.iterations);
  EXPECT_EQ(actual.correspondences, expected.correspondences);
  EXPECT_EQ(actual.degenerate, expected.degenerate);
  EXPECT_EQ(actual.message, expected.message);
  EXPECT_LT((actual.T_target_source.translation - expected.T_target_source.translation).norm(),
            tolerance);
  EXPECT_LT((expected.T_target_source.inverse() * actual.T_target_source).angle(), tolerance);
  EXPECT_NEAR(actual.rmse_m, expected.rmse_m, tolerance);
  EXPECT_LE((actual.information - expected.information).norm(),
            tolerance * expected.information.norm());
  EXPECT_LE((actual.normalized_eigenvalues - expected.normalized_eigenvalues).norm(), tolerance);
}

TEST(Icp, PreparedTargetGivesTheResultOfThePointVector) {
  const Pose3 T_target_source = TrueTargetSource();
  const Scene box = MakeBoxScene(T_target_source, 2000, 20000, 0.001, 1);
  const Pose3 guess = PerturbedGuess(T_target_source);
  const PointToPlaneTarget target(box.target);
  EXPECT_EQ(target.size(), box.target.size());
  EXPECT_EQ(target.normal_neighbours(), IcpOptions().normal_neighbours);
  const IcpResult expected = AlignPointToPlane(box.source, box.target, guess);
  ASSERT_TRUE(expected.converged()) << expected.message;
  // Once with the normals still to compute and once with them cached.
  ExpectSameResult(AlignPointToPlane(box.source, target, guess), expected, 1e-9);
  ExpectSameResult(AlignPointToPlane(box.source, target, guess), expected, 1e-9);

  // A degenerate case and other options: the single plane, 8 neighbours for the normals.
  std::mt19937 rng(2);
  const std::vector<Eigen::Vector3d> plane = SamplePlane(6000, 0.001, rng);
  const std::vector<Eigen::Vector3d> plane_source =
      Transform(T_target_source.inverse(), SamplePlane(1000, 0.001, rng));
  IcpOptions options;
  options.normal_neighbours = 8;
  options.max_correspondence_distance_m = 0.1;
  const IcpResult expected_plane = AlignPointToPlane(plane_source, plane, guess, options);
  ASSERT_TRUE(expected_plane.degenerate);
  ExpectSameResult(
      AlignPointToPlane(plane_source, PointToPlaneTarget(plane, options.normal_neighbours), guess,
                        options),
      expected_plane, 1e-9);
}

TEST(Icp, OnePreparedTargetServesManySources) {
  const Pose3 T_target_source = TrueTargetSource();
  std::mt19937 rng(10);
  const std::vector<Eigen::Vector3d> target_points = SampleBoxCorner(20000, 0.001, rng);
  const PointToPlaneTarget target(target_points);
  // Frames of a short sequence: the source pose moves by a few mm and a degree from frame to frame.
  for (int frame = 0; frame < 4; ++frame) {
    const Pose3 T_frame =
        Pose3::FromRotationVector(frame * kDegToRad * Eigen::Vector3d(0.2, 1.0, -0.4).normalized(),
                                  frame * Eigen::Vector3d(0.004, -0.003, 0.002)) *
        T_target_source;
    const std::vector<Eigen::Vector3d> source =
        Transform(T_frame.inverse(), SampleBoxCorner(1500 + 250 * frame, 0.001, rng));
    const Pose3 guess = PerturbedGuess(T_frame);
    const IcpResult result = AlignPointToPlane(source, target, guess);
    ASSERT_TRUE(result.converged()) << "frame " << frame << ": " << result.message;
    EXPECT_LT((result.T_target_source.translation - T_frame.translation).norm(), 0.001);
    EXPECT_LT((T_frame.inverse() * result.T_target_source).angle(), 0.05 * kDegToRad);
    ExpectSameResult(result, AlignPointToPlane(source, target_points, guess), 1e-9);
  }
}

// The target's normal cache is filled from both threads at once; each result must be the one of
// a target of its own.
TEST(Icp, PreparedTargetIsSharedAcrossThreads) {
  const Pose3 T_target_source = TrueTargetSource();
  const Scene first = MakeBoxScene(T_target_source, 1000, 8000, 0.001, 11);
  std::mt19937 rng(12);
  const std::vector<Eigen::Vector3d> second =
      Transform(T_target_source.inverse(), SampleBoxCorner(1000, 0.001, rng));
  const Pose3 guess = PerturbedGuess(T_target_source);
  const PointToPlaneTarget target(first.target);
  IcpResult result_first, result_second;
  std::thread thread([&] { result_first = AlignPointToPlane(first.source, target, guess); });
  result_second = AlignPointToPlane(second, target, guess);
  thread.join();
  ExpectSameResult(result_first, AlignPointToPlane(first.source, first.target, guess), 1e-9);
  ExpectSameResult(result_second, AlignPointToPlane(second, first.target, guess), 1e-9);
}

TEST(Icp, PreparedTargetEdgeCases) {
  std::mt19937 rng(13);
  std::vector<Eigen::Vector3d> points = SampleBoxCorner(500, 0.001, rng);
  points.push_back(Eigen::Vector3d(std::nan(""), 0.0, 0.0));
  PointToPlaneTarget target(points, 8);
  EXPECT_EQ(target.size(), 500u);
  EXPECT_EQ(target.normal_neighbours(), 8);
  EXPECT_THROW(PointToPlaneTarget(points, 2), InputError);

  PointToPlaneTarget moved = std::move(target);
  EXPECT_EQ(moved.size(), 500u);
  EXPECT_TRUE(target.empty());  // NOLINT(bugprone-use-after-move): moved-from is empty
  const IcpResult from_moved = AlignPointToPlane(points, target, Pose3::Identity());
  EXPECT_FALSE(from_moved.converged());
  EXPECT_EQ(from_moved.message, "target cloud has no finite points");
  const IcpResult empty_target =
      AlignPointToPlane(points, PointToPlaneTarget({}), Pose3::Identity());
  EXPECT_EQ(empty_target.message, "target cloud has no finite points");
  EXPECT_EQ(AlignPointToPlane({}, moved, Pose3::Identity()).message,
            "source cloud has no finite points");
}

// The box corner from 8000 source points, 2000 of them used: the tolerances of the 2000-point case
// above, and the same points every time.
TEST(Icp, SubsampledSourceKeepsAccuracy) {
  const Pose3 T_target_source = TrueTargetSource();
  const Scene scene = MakeBoxScene(T_target_source, 8000, 20000, 0.001, 14);
  const PointToPlaneTarget target(scene.target);
  IcpOptions options;
  options.max_source_points = 2000;
  const Pose3 guess = PerturbedGuess(T_target_source);
  const IcpResult result = AlignPointToPlane(scene.source, target, guess, options);
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_FALSE(result.degenerate);
  const double translation_error_m =
      (result.T_target_source.translation - T_target_source.translation).norm();
  const double rotation_error_deg =
      (T_target_source.inverse() * result.T_target_source).angle() / kDegToRad;
  EXPECT_LT(translation_error_m, 0.001);
  EXPECT_LT(rotation_error_deg, 0.05);
  EXPECT_LE(result.correspondences, 2000);
  EXPECT_GT(result.correspondences, 1500);
  EXPECT_GT(result.normalized_eigenvalues(0), 0.1 * result.normalized_eigenvalues(5));
  // Every 4th point (the faces alternate with the index, so each keeps its share).
  std::vector<Eigen::Vector3d> every_fourth;
  for (size_t i = 0; i < scene.source.size(); i += 4) every_fourth.push_back(scene.source[i]);
  ExpectSameResult(result, AlignPointToPlane(every_fourth, target, guess), 1e-9);

  // Fewer points used, less information: about a quarter of the full cloud's.
  const IcpResult full = AlignPointToPlane(scene.source, target, guess);
  ASSERT_TRUE(full.converged());
  const double information_ratio = result.information.trace() / full.information.trace();
  EXPECT_GT(information_ratio, 0.2);
  EXPECT_LT(information_ratio, 0.3);
  std::printf(
      "[ Icp ] 2000 of 8000 source points: translation error %.4f mm, rotation error "
      "%.5f deg (all points: %.4f mm, %.5f deg)\n",
      1e3 * translation_error_m, rotation_error_deg,
      1e3 * (full.T_target_source.translation - T_target_source.translation).norm(),
      (T_target_source.inverse() * full.T_target_source).angle() / kDegToRad);

  // More points allowed than there are: all of them.
  options.max_source_points = 100000;
  ExpectSameResult(AlignPointToPlane(scene.source, target, guess, options), full, 1e-9);
}

// Two views of a rough height field that overlap by 70 % (the source seen 0.3 m to the side),
// sampled on a depth camera's regular grid with 1 mm noise: the source points beyond the target's
// edge have no true partner. Associated with the target's border points they pull the pose to one
// side (on the synthetic odometry loop, a rotation error growing with the baseline); with the
// border points left out (IcpOptions::boundary_ratio) ICP recovers the truth.
TEST(Icp, PartialOverlapIsNotPulledToTheTargetBorder) {
  auto surface = [](double x, double y) {
    return 1.0 + 0.06 * std::sin(15.0 * x) * std::cos(12.0 * y) + 0.04 * std::sin(23.0 * y + 1.0) +
           0.03 * std::cos(19.0 * x - 7.0 * y);
  };
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.001);
  auto view = [&](double x0) {
    std::vector<Eigen::Vector3d> points;
    for (double x = x0 - 0.5; x <= x0 + 0.5 + 1e-9; x += 0.01)
      for (double y = -0.4; y <= 0.4 + 1e-9; y += 0.01)
        points.emplace_back(x, y, surface(x, y) + noise(rng));
    return points;
  };
  const Pose3 T_target_source =
      Pose3::FromRotationVector(1.0 * kDegToRad * Eigen::Vector3d(0.2, -0.5, 1.0).normalized(),
                                Eigen::Vector3d(0.3, 0.0, 0.0));
  const std::vector<Eigen::Vector3d> target = view(0.0);
  // The source sees the world shifted by 0.3 m; its points in its own frame.
  std::vector<Eigen::Vector3d> source_world = view(0.3);
  const std::vector<Eigen::Vector3d> source = Transform(T_target_source.inverse(), source_world);
  const Pose3 guess =
      Pose3::FromRotationVector(0.5 * kDegToRad * Eigen::Vector3d(1.0, 0.0, 1.0).normalized(),
                                Eigen::Vector3d(0.005, -0.004, 0.003)) *
      T_target_source;

  IcpOptions options;
  options.boundary_ratio = 0.3;  // the grid sampling the test is meant for
  const IcpResult result = AlignPointToPlane(source, target, guess, options);
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_FALSE(result.degenerate);
  const Vector6d error = RightTangentError(result.T_target_source, T_target_source);
  IcpOptions all_points = options;
  all_points.boundary_ratio = 0.0;
  const IcpResult with_border = AlignPointToPlane(source, target, guess, all_points);
  ASSERT_TRUE(with_border.converged()) << with_border.message;
  const Vector6d error_with_border =
      RightTangentError(with_border.T_target_source, T_target_source);
  std::printf("[ Icp ] 70 %% overlap: %.3f mm, %.4f deg (border points kept: %.3f mm, %.4f deg)\n",
              1e3 * error.head<3>().norm(), error.tail<3>().norm() / kDegToRad,
              1e3 * error_with_border.head<3>().norm(),
              error_with_border.tail<3>().norm() / kDegToRad);
  EXPECT_LT(error.head<3>().norm(), 0.5e-3);
  EXPECT_LT(error.tail<3>().norm(), 0.02 * kDegToRad);
  // The cause it removes: with the border points the same data gives several times the error.
  EXPECT_GT(error_with_border.head<3>().norm(), 3.0 * error.head<3>().norm());
}

TEST(Icp, BadOptionsThrow) {
  std::mt19937 rng(7);
  const std::vector<Eigen::Vector3d> cloud = SampleBoxCorner(100, 0.001, rng);
  IcpOptions bad;
  bad.max_correspondence_distance_m = 0.0;
  EXPECT_THROW(AlignPointToPlane(cloud, cloud, Pose3::Identity(), bad), InputError);
  bad = IcpOptions();
  bad.normal_neighbours = 2;
  EXPECT_THROW(AlignPointToPlane(cloud, cloud, Pose3::Identity(), bad), InputError);
  bad = IcpOptions();
  bad.boundary_ratio = -0.1;
  EXPECT_THROW(AlignPointToPlane(cloud, cloud, Pose3::Identity(), bad), InputError);
  EXPECT_THROW(PointToPlaneTarget(cloud, 12, -0.1), InputError);
  bad = IcpOptions();
  bad.huber_k = -1.0;
  EXPECT_THROW(AlignPointToPlane(cloud, cloud, Pose3::Identity(), bad), InputError);
  bad = IcpOptions();
  bad.max_source_points = -1;
  EXPECT_THROW(AlignPointToPlane(cloud, cloud, Pose3::Identity(), bad), InputError);
  EXPECT_THROW(AlignPointToPlane(cloud, PointToPlaneTarget(cloud), Pose3::Identity(), bad),
               InputError);
}

}  // namespace
}  // namespace cairn
