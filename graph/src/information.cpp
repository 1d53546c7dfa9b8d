#include "cairn/graph/information.h"

#include "cairn/graph/pose.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace cairn {
namespace {

// Relative tolerances of RepairToPositiveSemiDefinite.
constexpr double kRepairEigenvalueTolerance = 1e-12;
constexpr double kRepairAsymmetryTolerance = 1e-12;

template <int N>
double MaxAsymmetry(const Eigen::Matrix<double, N, N>& m) {
  return (m - m.transpose()).cwiseAbs().maxCoeff();
}

}  // namespace

template <int N>
bool RepairToPositiveSemiDefinite(Eigen::Matrix<double, N, N>& m) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const double max_abs = m.cwiseAbs().maxCoeff();
  const bool asymmetric = MaxAsymmetry(m) > kRepairAsymmetryTolerance * max_abs;
  // Symmetrise. Exactly symmetric input is returned bit-exactly: (a + a) / 2 == a.
  const Matrix symmetric = 0.5 * (m + m.transpose());
  m = symmetric;

  // Fast path: a successful Cholesky factorisation proves positive definiteness (most matrices).
  if (Eigen::LLT<Matrix>(m).info() == Eigen::Success) return asymmetric;

  const Eigen::SelfAdjointEigenSolver<Matrix> solver(m);
  const auto& eigenvalues = solver.eigenvalues();  // increasing
  const double scale = eigenvalues.cwiseAbs().maxCoeff();
  if (eigenvalues(0) >= -kRepairEigenvalueTolerance * scale) return asymmetric;

  const auto& v = solver.eigenvectors();
  const Eigen::Matrix<double, N, 1> clamped = eigenvalues.cwiseMax(0.0);
  const Matrix repaired = v * clamped.asDiagonal() * v.transpose();
  m = 0.5 * (repaired + repaired.transpose());
  return true;
}

template <int N>
bool IsPositiveSemiDefinite(const Eigen::Matrix<double, N, N>& m, double relative_tolerance) {
  using Matrix = Eigen::Matrix<double, N, N>;
  if (!m.allFinite()) return false;
  const double max_abs = m.cwiseAbs().maxCoeff();
  if (MaxAsymmetry(m) > relative_tolerance * max_abs) return false;
  const Matrix symmetric = 0.5 * (m + m.transpose());
  if (Eigen::LLT<Matrix>(symmetric).info() == Eigen::Success) return true;
  const Eigen::SelfAdjointEigenSolver<Matrix> solver(symmetric, Eigen::EigenvaluesOnly);
  const auto& eigenvalues = solver.eigenvalues();
  const double scale = eigenvalues.cwiseAbs().maxCoeff();
  return eigenvalues(0) >= -relative_tolerance * scale;
}

namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

// The inverse of a symmetric PSD matrix (an information's covariance, or a covariance's
// information); eigenvalues below 1e-12 of the largest are raised to that bound first.
Matrix6 RegularisedInverse(const Matrix6& information) {
  const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(0.5 * (information + information.transpose()));
  const double floor = std::max(1e-12 * eigen.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::Matrix<double, 6, 1> inverse = eigen.eigenvalues().cwiseMax(floor).cwiseInverse();
  return eigen.eigenvectors() * inverse.asDiagonal() * eigen.eigenvectors().transpose();
}

}  // namespace

Matrix6 ComposedInformation(const Matrix6& information_ab, const Pose3& T_b_c,
                            const Matrix6& information_bc) {
  const Eigen::Matrix3d R_c_b = T_b_c.rotation_matrix().transpose();
  const Eigen::Vector3d& t = T_b_c.translation;
  Eigen::Matrix3d t_cross;
  t_cross << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  Matrix6 J = Matrix6::Zero();
  J.topLeftCorner<3, 3>() = R_c_b;
  J.topRightCorner<3, 3>() = -R_c_b * t_cross;
  J.bottomRightCorner<3, 3>() = R_c_b;
  const Matrix6 covariance =
      J * RegularisedInverse(information_ab) * J.transpose() + RegularisedInverse(information_bc);
  Matrix6 information = RegularisedInverse(covariance);
  return 0.5 * (information + information.transpose());
}

template bool RepairToPositiveSemiDefinite<3>(Eigen::Matrix<double, 3, 3>&);
template bool RepairToPositiveSemiDefinite<6>(Eigen::Matrix<double, 6, 6>&);
template bool IsPositiveSemiDefinite<3>(const Eigen::Matrix<double, 3, 3>&, double);
template bool IsPositiveSemiDefinite<6>(const Eigen::Matrix<double, 6, 6>&, double);

}  // namespace cairn
