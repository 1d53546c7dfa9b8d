// Residuals: autodiff Jacobians of the reference functors against central numerical differences,
// the optimiser's analytic cost functions against autodiff (values and tangent-space Jacobians),
// closed-form values of each objective, and the manifold invariants of the pose parameterisation.

#include <cmath>
#include <random>

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold_test_utils.h>
#include <ceres/numeric_diff_cost_function.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "backend/src/pose_parameters.h"

namespace cairn::internal {
namespace {
Pose3 RandomPose3ForManifold(std::mt19937& rng);

Pose3 RandomPose3(std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  return Pose3::FromRotationVector(Eigen::Vector3d(n(rng), n(rng), n(rng)),
                                   Eigen::Vector3d(n(rng), n(rng), n(rng)));
}

Eigen::Matrix<double, 6, 6> RandomInformation6(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, 6, 6> A;
  for (int i = 0; i < 36; ++i) A.data()[i] = n(rng);
  return A * A.transpose() + 0.5 * Eigen::Matrix<double, 6, 6>::Identity();
}

// Compares the Jacobians of `autodiff` with central differences of the same functor.
template <class Functor, int R, int P>
void ExpectJacobiansMatch(Functor* functor_for_numeric, const ceres::CostFunction& autodiff,
                          const double* a, const double* b, double tolerance) {
  ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, R, P, P> numeric(functor_for_numeric);
  const double* params[2] = {a, b};
  double r1[R], r2[R];
  double ja1[R * P], jb1[R * P], ja2[R * P], jb2[R * P];
  double* j1[2] = {ja1, jb1};
  double* j2[2] = {ja2, jb2};
  ASSERT_TRUE(autodiff.Evaluate(params, r1, j1));
  ASSERT_TRUE(numeric.Evaluate(params, r2, j2));
  for (int i = 0; i < R; ++i) EXPECT_NEAR(r1[i], r2[i], 1e-12);
  for (int i = 0; i < R * P; ++i) {
    EXPECT_NEAR(ja1[i], ja2[i], tolerance) << "d r / d pose_i, entry " << i;
    EXPECT_NEAR(jb1[i], jb2[i], tolerance) << "d r / d pose_j, entry " << i;
  }
}

class Residual3Test : public ::testing::TestWithParam<ObjectiveKind> {};

TEST_P(Residual3Test, AutodiffJacobiansMatchNumericalDifferences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    Constraint3 c;
    c.T_from_to = RandomPose3(rng, 0.8);
    c.information = RandomInformation6(rng);
    const Pose3 Ti = RandomPose3(rng, 1.0);
    const Pose3 Tj = Ti * c.T_from_to * RandomPose3(rng, 0.3);
    double a[7], b[7];
    PoseParameters<Pose3>::Write(Ti, a);
    PoseParameters<Pose3>::Write(Tj, b);
    bool repaired = true;
    MakeCostFunction(c, GetParam(), &repaired);
    EXPECT_FALSE(repaired);
    if (GetParam() == ObjectiveKind::kSeSync) {
      ExpectJacobiansMatch<ChordalPose3Residual, 12, 7>(
          new ChordalPose3Residual(c.T_from_to, 2.0, 3.0),
          ceres::AutoDiffCostFunction<ChordalPose3Residual, 12, 7, 7>(
              new ChordalPose3Residual(c.T_from_to, 2.0, 3.0)),
          a, b, 1e-6);
    } else {
      const auto U = ComputeSqrtInformation<6>(c.information).U;
      const bool half = GetParam() == ObjectiveKind::kG2o;
      ExpectJacobiansMatch<RelativePose3Residual, 6, 7>(
          new RelativePose3Residual(c.T_from_to, U, half),
          ceres::AutoDiffCostFunction<RelativePose3Residual, 6, 7, 7>(
              new RelativePose3Residual(c.T_from_to, U, half)),
          a, b, 1e-6);
    }
  }
}

// The autodiff reference of MakeCostFunction's cost: the same functor and weights.
std::unique_ptr<ceres::CostFunction> AutodiffCost(const Constraint3& c, ObjectiveKind kind) {
  if (kind == ObjectiveKind::kSeSync) {
    const double kappa = RotationPrecision3(c.information.block<3, 3>(3, 3));
    const double tau = TranslationPrecision<3>(c.information.block<3, 3>(0, 0));
    return std::make_unique<ceres::AutoDiffCostFunction<ChordalPose3Residual, 12, 7, 7>>(
        new ChordalPose3Residual(c.T_from_to, kappa, tau));
  }
  return std::make_unique<ceres::AutoDiffCostFunction<RelativePose3Residual, 6, 7, 7>>(
      new RelativePose3Residual(c.T_from_to, ComputeSqrtInformation<6>(c.information).U,
                                kind == ObjectiveKind::kG2o));
}

// Residuals (1e-12) and Jacobians in the tangent space, J P with P the manifold's PlusJacobian
// (1e-9), of the analytic cost against autodiff; also with one block's Jacobian not requested.
void ExpectAnalyticMatchesAutodiff3(const ceres::CostFunction& analytic,
                                    const ceres::CostFunction& autodiff, const double* a,
                                    const double* b, const std::string& what) {
  const int R = analytic.num_residuals();
  ASSERT_EQ(R, autodiff.num_residuals());
  const auto manifold = PoseParameters<Pose3>::MakeManifold();
  const double* params[2] = {a, b};
  std::vector<double> r1(R), r2(R), r3(R);
  std::vector<double> ja1(R * 7), jb1(R * 7), ja2(R * 7), jb2(R * 7), jb3(R * 7);
  double* j1[2] = {ja1.data(), jb1.data()};
  double* j2[2] = {ja2.data(), jb2.data()};
  double* j3[2] = {nullptr, jb3.data()};
  ASSERT_TRUE(analytic.Evaluate(params, r1.data(), j1));
  ASSERT_TRUE(autodiff.Evaluate(params, r2.data(), j2));
  ASSERT_TRUE(analytic.Evaluate(params, r3.data(), j3));
  for (int k = 0; k < R; ++k) {
    EXPECT_NEAR(r1[k], r2[k], 1e-12 * (1.0 + std::abs(r2[k]))) << what << ", residual " << k;
    EXPECT_EQ(r1[k], r3[k]) << what;
  }
  for (int block = 0; block < 2; ++block) {
    using Ambient = Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor>;
    const Eigen::Map<const Ambient> J_analytic(j1[block], R, 7), J_autodiff(j2[block], R, 7);
    Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
    ASSERT_TRUE(manifold->PlusJacobian(params[block], P.data()));
    const Eigen::MatrixXd T_analytic = J_analytic * P, T_autodiff = J_autodiff * P;
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < 6; ++c)
        EXPECT_NEAR(T_analytic(r, c), T_autodiff(r, c), 1e-9)
            << what << ", d r" << r << " / d pose_" << (block == 0 ? "i" : "j") << "[" << c << "]";
  }
  for (int k = 0; k < R * 7; ++k) EXPECT_EQ(jb1[k], jb3[k]) << what;
}

TEST_P(Residual3Test, AnalyticJacobiansMatchAutodiff) {
  std::mt19937 rng(17);
  // Error rotations from zero (the small-angle series) over typical (0.3) to large (up to and
  // beyond pi, where the rotation vector wraps).
  for (const double error_scale : {0.0, 1e-7, 1e-4, 0.3, 1.5, 3.0}) {
    for (int trial = 0; trial < 10; ++trial) {
      Constraint3 c;
      c.T_from_to = RandomPose3(rng, 0.8);
      c.information = RandomInformation6(rng);
      const Pose3 Ti = RandomPose3(rng, 1.0);
      const Pose3 Tj = Ti * c.T_from_to * RandomPose3(rng, error_scale);
      double a[7], b[7];
      PoseParameters<Pose3>::Write(Ti, a);
      PoseParameters<Pose3>::Write(Tj, b);
      bool repaired = false;
      const auto analytic = MakeCostFunction(c, GetParam(), &repaired);
      const auto autodiff = AutodiffCost(c, GetParam());
      ExpectAnalyticMatchesAutodiff3(*analytic, *autodiff, a, b,
                                     "error scale " + std::to_string(error_scale));
    }
  }
}

// With isotropic information w_t I, w_R I and a pure rotation error of angle theta about an axis:
// default -> w_R theta^2, g2o -> w_R sin^2(theta/2), se-sync -> 4 w_R sin^2(theta/2) (kappa =
// w_R/2,
// ||R_j - R_i R~||_F^2 = 8 sin^2(theta/2)); and a pure translation error d: w_t |d|^2 in all three.
TEST_P(Residual3Test, ClosedFormValuesOnIsotropicInformation) {
  const double w_t = 4.0, w_R = 9.0, theta = 0.7;
  Constraint3 c;
  c.T_from_to =
      Pose3::FromRotationVector(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(1, 2, 3));
  c.information.setZero();
  c.information.diagonal() << w_t, w_t, w_t, w_R, w_R, w_R;
  const Pose3 Ti =
      Pose3::FromRotationVector(Eigen::Vector3d(0.5, 0.1, -0.4), Eigen::Vector3d(-1, 0, 2));
  const Pose3 rot_err =
      Pose3::FromRotationVector(theta * Eigen::Vector3d(0, 0.6, 0.8), Eigen::Vector3d::Zero());
  const Pose3 Tj = Ti * c.T_from_to * rot_err;
  double a[7], b[7];
  PoseParameters<Pose3>::Write(Ti, a);
  PoseParameters<Pose3>::Write(Tj, b);
  bool repaired = false;
  const auto cost = MakeCostFunction(c, GetParam(), &repaired);
  std::vector<double> r(cost->num_residuals());
  const double* params[2] = {a, b};
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  double f = 0.0;
  for (double v : r) f += v * v;
  const double s2 = std::pow(std::sin(theta / 2), 2);
  const double expected = GetParam() == ObjectiveKind::kDefault ? w_R * theta * theta
                          : GetParam() == ObjectiveKind::kG2o   ? w_R * s2
                                                                : 4.0 * w_R * s2;
  EXPECT_NEAR(f, expected, 1e-12);

  // Translation-only error d, expressed in frame j (g2o's error frame): |d|^2 w_t in every
  // objective.
  const Eigen::Vector3d d(0.3, -0.4, 1.2);
  const Pose3 Tj2 = Ti * c.T_from_to * Pose3(Eigen::Quaterniond::Identity(), d);
  PoseParameters<Pose3>::Write(Tj2, b);
  ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
  f = 0.0;
  for (double v : r) f += v * v;
  EXPECT_NEAR(f, w_t * d.squaredNorm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Objectives, Residual3Test,
                         ::testing::Values(ObjectiveKind::kDefault, ObjectiveKind::kG2o,
                                           ObjectiveKind::kSeSync),
                         [](const auto& test_info) {
                           return std::string(test_info.param == ObjectiveKind::kDefault ? "Default"
                                              : test_info.param == ObjectiveKind::kG2o   ? "G2o"
                                                                                       : "SeSync");
                         });

TEST(Residual2Test, AutodiffJacobiansMatchNumericalDifferences) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose2 m(n(rng), n(rng), n(rng));
    Eigen::Matrix3d A;
    for (int i = 0; i < 9; ++i) A.data()[i] = n(rng);
    const Eigen::Matrix3d info = A * A.transpose() + Eigen::Matrix3d::Identity();
    const double a[3] = {n(rng), n(rng), n(rng)};
    const double b[3] = {n(rng), n(rng), n(rng)};
    const auto U = ComputeSqrtInformation<3>(info).U;
    ExpectJacobiansMatch<RelativePose2Residual, 3, 3>(
        new RelativePose2Residual(m, U),
        ceres::AutoDiffCostFunction<RelativePose2Residual, 3, 3, 3>(
            new RelativePose2Residual(m, U)),
        a, b, 1e-6);
    ExpectJacobiansMatch<ChordalPose2Residual, 6, 3>(
        new ChordalPose2Residual(m, 2.0, 5.0),
        ceres::AutoDiffCostFunction<ChordalPose2Residual, 6, 3, 3>(
            new ChordalPose2Residual(m, 2.0, 5.0)),
        a, b, 1e-6);
  }
}

TEST(Residual2Test, AnalyticJacobiansMatchAutodiff) {
  std::mt19937 rng(23);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    Constraint2 c;
    c.T_from_to = Pose2(n(rng), n(rng), 3.0 * n(rng));
    Eigen::Matrix3d A;
    for (int i = 0; i < 9; ++i) A.data()[i] = n(rng);
    c.information = A * A.transpose() + Eigen::Matrix3d::Identity();
    const double a[3] = {n(rng), n(rng), 4.0 * n(rng)};
    const double b[3] = {n(rng), n(rng), 4.0 * n(rng)};
    const double* params[2] = {a, b};
    const auto U = ComputeSqrtInformation<3>(c.information).U;
    const double kappa = c.information(2, 2);
    const double tau = TranslationPrecision<2>(c.information.block<2, 2>(0, 0));
    for (ObjectiveKind kind : {ObjectiveKind::kDefault, ObjectiveKind::kSeSync}) {
      bool repaired = false;
      const auto analytic = MakeCostFunction(c, kind, &repaired);
      std::unique_ptr<ceres::CostFunction> autodiff;
      if (kind == ObjectiveKind::kSeSync)
        autodiff = std::make_unique<ceres::AutoDiffCostFunction<ChordalPose2Residual, 6, 3, 3>>(
            new ChordalPose2Residual(c.T_from_to, kappa, tau));
      else
        autodiff = std::make_unique<ceres::AutoDiffCostFunction<RelativePose2Residual, 3, 3, 3>>(
            new RelativePose2Residual(c.T_from_to, U));
      const int R = analytic->num_residuals();
      std::vector<double> r1(R), r2(R), ja1(3 * R), jb1(3 * R), ja2(3 * R), jb2(3 * R);
      double* j1[2] = {ja1.data(), jb1.data()};
      double* j2[2] = {ja2.data(), jb2.data()};
      ASSERT_TRUE(analytic->Evaluate(params, r1.data(), j1));
      ASSERT_TRUE(autodiff->Evaluate(params, r2.data(), j2));
      for (int k = 0; k < R; ++k) EXPECT_NEAR(r1[k], r2[k], 1e-12 * (1.0 + std::abs(r2[k])));
      for (int k = 0; k < 3 * R; ++k) {
        EXPECT_NEAR(ja1[k], ja2[k], 1e-9) << ToString(kind) << ", d r / d pose_i, entry " << k;
        EXPECT_NEAR(jb1[k], jb2[k], 1e-9) << ToString(kind) << ", d r / d pose_j, entry " << k;
      }
    }
  }
}

// 2D closed forms: default wrap(dtheta)^2 w, se-sync 4 kappa (1 - cos dtheta), including wrapping
// across +-pi.
TEST(Residual2Test, ClosedFormValuesAndAngleWrapping) {
  Constraint2 c;
  c.T_from_to = Pose2(1.0, 0.5, 3.0);
  c.information = Eigen::Vector3d(2.0, 2.0, 7.0).asDiagonal();
  const double a[3] = {0.2, -0.3, 0.4};
  const double dtheta = 0.5;
  // theta_j = theta_i + theta~ + dtheta crosses pi: wrapped difference must be dtheta.
  const Pose2 Tj = Pose2(a[0], a[1], a[2]) * c.T_from_to * Pose2(0, 0, dtheta);
  const double b[3] = {Tj.translation.x(), Tj.translation.y(), Tj.theta};
  const double* params[2] = {a, b};
  for (ObjectiveKind kind : {ObjectiveKind::kDefault, ObjectiveKind::kSeSync}) {
    bool repaired = false;
    const auto cost = MakeCostFunction(c, kind, &repaired);
    std::vector<double> r(cost->num_residuals());
    ASSERT_TRUE(cost->Evaluate(params, r.data(), nullptr));
    double f = 0.0;
    for (double v : r) f += v * v;
    const double expected = kind == ObjectiveKind::kDefault ? 7.0 * dtheta * dtheta
                                                            : 4.0 * 7.0 * (1.0 - std::cos(dtheta));
    EXPECT_NEAR(f, expected, 1e-12) << ToString(kind);
  }
}

TEST(SqrtInformationTest, FactorIsOnTheCorrectSideAndIndefiniteIsRepaired) {
  std::mt19937 rng(11);
  const Eigen::Matrix<double, 6, 6> omega = RandomInformation6(rng);
  const auto s = ComputeSqrtInformation<6>(omega);
  EXPECT_FALSE(s.repaired);
  EXPECT_LT((s.U.transpose() * s.U - omega).norm(), 1e-10 * omega.norm());
  // Indefinite: [[1, 2], [2, 1]] has eigenvalues 3 and -1 -> nearest PSD is 1.5 [[1,1],[1,1]].
  Eigen::Matrix3d indefinite;
  indefinite << 1, 2, 0, 2, 1, 0, 0, 0, 5;
  const auto r = ComputeSqrtInformation<3>(indefinite);
  EXPECT_TRUE(r.repaired);
  Eigen::Matrix3d expected;
  expected << 1.5, 1.5, 0, 1.5, 1.5, 0, 0, 0, 5;
  EXPECT_LT((r.U.transpose() * r.U - expected).norm(), 1e-12);
}

Pose3 RandomPose3ForManifold(std::mt19937& rng) { return RandomPose3(rng); }

}  // namespace
}  // namespace cairn::internal

// The macro refers to Ceres' test helpers unqualified, so it is used inside namespace ceres.
namespace ceres {
namespace {
TEST(PoseManifoldTest, InvariantsHold) {
  const auto manifold_ptr = cairn::internal::PoseParameters<cairn::Pose3>::MakeManifold();
  const ceres::Manifold& manifold = *manifold_ptr;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    double x[7];
    cairn::internal::PoseParameters<cairn::Pose3>::Write(
        cairn::internal::RandomPose3ForManifold(rng), x);
    Eigen::VectorXd xv = Eigen::Map<Eigen::VectorXd>(x, 7);
    Eigen::VectorXd delta(6);
    std::normal_distribution<double> n(0.0, 0.3);
    for (int i = 0; i < 6; ++i) delta[i] = n(rng);
    Eigen::VectorXd y(7);
    manifold.Plus(xv.data(), delta.data(), y.data());
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, xv, delta, y, 1e-9);
  }
}

}  // namespace
}  // namespace ceres
