// ComposedInformation: the information of a chain of two poses, against its closed form and a
// Monte Carlo estimate.

#include "cairn/graph/information.h"

#include <random>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "cairn/graph/pose.h"

namespace cairn {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Right perturbation of pose.h: T * Pose3(Exp(omega), dt), tangent [dt, omega].
Pose3 Perturbed(const Pose3& T, const Vector6& xi) {
  return T * Pose3::FromRotationVector(xi.tail<3>(), xi.head<3>());
}

Vector6 Tangent(const Pose3& T_reference, const Pose3& T) {
  const Pose3 d = T_reference.inverse() * T;
  const Eigen::AngleAxisd r(d.rotation);
  Vector6 xi;
  xi.head<3>() = d.translation;
  xi.tail<3>() = r.axis() * r.angle();
  return xi;
}

Matrix6 RandomCovariance(std::mt19937& rng, double translation_sigma, double rotation_sigma) {
  std::normal_distribution<double> n(0.0, 1.0);
  Matrix6 A;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = n(rng);
  Matrix6 C = 0.1 * A * A.transpose() + Matrix6::Identity();
  Vector6 scale;
  scale << Eigen::Vector3d::Constant(translation_sigma), Eigen::Vector3d::Constant(rotation_sigma);
  return scale.asDiagonal() * C * scale.asDiagonal();
}

TEST(ComposedInformation, WithoutMotionTheCovariancesAdd) {
  std::mt19937 rng(3);
  const Matrix6 C_ab = RandomCovariance(rng, 0.01, 0.005);
  const Matrix6 C_bc = RandomCovariance(rng, 0.02, 0.002);
  const Matrix6 I_ac = ComposedInformation(C_ab.inverse(), Pose3(), C_bc.inverse());
  EXPECT_LT((I_ac.inverse() - (C_ab + C_bc)).norm(), 1e-9 * (C_ab + C_bc).norm());
}

// 20,000 samples of the two parts' errors: the composed pose's empirical covariance matches the
// prediction within 5 % (relative Frobenius norm).
TEST(ComposedInformation, MatchesTheSpreadOfComposedSamples) {
  std::mt19937 rng(11);
  const Matrix6 C_ab = RandomCovariance(rng, 0.003, 0.002);
  const Matrix6 C_bc = RandomCovariance(rng, 0.002, 0.003);
  const Pose3 T_a_b = Pose3::FromRotationVector({0.1, -0.3, 0.2}, {0.4, 0.1, -0.2});
  const Pose3 T_b_c = Pose3::FromRotationVector({-0.2, 0.25, 0.1}, {0.8, -0.5, 0.3});
  const Pose3 T_a_c = T_a_b * T_b_c;
  const Matrix6 L_ab = C_ab.llt().matrixL(), L_bc = C_bc.llt().matrixL();
  std::normal_distribution<double> n(0.0, 1.0);
  Matrix6 empirical = Matrix6::Zero();
  constexpr int kSamples = 20000;
  for (int s = 0; s < kSamples; ++s) {
    Vector6 z_ab, z_bc;
    for (int i = 0; i < 6; ++i) {
      z_ab(i) = n(rng);
      z_bc(i) = n(rng);
    }
    const Pose3 sample = Perturbed(T_a_b, L_ab * z_ab) * Perturbed(T_b_c, L_bc * z_bc);
    const Vector6 xi = Tangent(T_a_c, sample);
    empirical += xi * xi.transpose() / kSamples;
  }
  const Matrix6 predicted = ComposedInformation(C_ab.inverse(), T_b_c, C_bc.inverse()).inverse();
  EXPECT_LT((empirical - predicted).norm(), 0.05 * predicted.norm()) << "predicted\n"
                                                                     << predicted << "\nempirical\n"
                                                                     << empirical;
}

// A part that leaves a direction unconstrained (zero information along x) leaves the chain's
// information near zero along that direction, and finite elsewhere.
TEST(ComposedInformation, AnUnconstrainedDirectionStaysUnconstrained) {
  Matrix6 I_ab = Matrix6::Identity() * 1e4;
  I_ab(0, 0) = 0.0;
  const Matrix6 I_bc = Matrix6::Identity() * 1e4;
  const Matrix6 I_ac = ComposedInformation(I_ab, Pose3(), I_bc);
  EXPECT_LT(I_ac(0, 0), 1e-3);
  EXPECT_NEAR(I_ac(1, 1), 0.5e4, 1.0);
  EXPECT_TRUE(IsPositiveSemiDefinite(I_ac));
}

}  // namespace
}  // namespace cairn
