#pragma once
// Square root of an information matrix with the factor on the correct side: Omega = U^T U, so that
// |U e|^2 = e^T Omega e for every e. Positive definite Omega (the usual case): U = L^T from the
// Cholesky factorisation Omega = L L^T. Otherwise from the eigen-decomposition Omega = V diag(l)
// V^T, U = diag(sqrt(max(l, 0))) V^T; negative eigenvalues (indefinite input) are clamped to zero,
// which is the nearest positive semi-definite matrix in the Frobenius norm. Any two such U differ
// by an orthogonal factor on the left, so the objective, J^T J and J^T r (hence every Gauss-Newton
// and Levenberg-Marquardt step) do not depend on which one is used.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace cairn::internal {

template <int N>
struct SqrtInformation {
  Eigen::Matrix<double, N, N> U = Eigen::Matrix<double, N, N>::Identity();
  bool repaired = false;  // some eigenvalue was clearly negative and was clamped
};

template <int N>
SqrtInformation<N> ComputeSqrtInformation(const Eigen::Matrix<double, N, N>& information) {
  const Eigen::Matrix<double, N, N> symmetric = 0.5 * (information + information.transpose());
  SqrtInformation<N> result;
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(symmetric);
  if (llt.info() == Eigen::Success) {
    result.U = llt.matrixU();
    return result;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eigen(symmetric);
  const auto& values = eigen.eigenvalues();
  const double scale = values.cwiseAbs().maxCoeff();
  result.repaired = values.minCoeff() < -1e-12 * scale;
  result.U = values.cwiseMax(0.0).cwiseSqrt().asDiagonal() * eigen.eigenvectors().transpose();
  return result;
}

// tr(A^-1) of a symmetric 2x2 or 3x3 matrix A (lower triangle read) by cofactors, when A is
// positive definite (Sylvester's criterion on the leading minors); false otherwise.
inline bool TraceOfInverseIfPositiveDefinite(const Eigen::Matrix2d& A, double* trace_inv) {
  const double det = A(0, 0) * A(1, 1) - A(1, 0) * A(1, 0);
  if (!(A(0, 0) > 0.0 && det > 0.0)) return false;
  *trace_inv = (A(0, 0) + A(1, 1)) / det;
  return true;
}
inline bool TraceOfInverseIfPositiveDefinite(const Eigen::Matrix3d& A, double* trace_inv) {
  const double a = A(0, 0), b = A(1, 0), c = A(2, 0), d = A(1, 1), e = A(2, 1), f = A(2, 2);
  const double minor01 = a * d - b * b;  // cofactor of f
  const double cof_a = d * f - e * e, cof_d = a * f - c * c;
  const double det = a * cof_a - b * (b * f - e * c) + c * (b * e - d * c);
  if (!(a > 0.0 && minor01 > 0.0 && det > 0.0)) return false;
  *trace_inv = (cof_a + cof_d + minor01) / det;
  return true;
}

// SE-Sync's scalar precisions from the diagonal blocks (REFERENCE.md 2.1): tau = d /
// tr(Omega_tt^-1), and kappa = 3 / (2 tr(Omega_RR^-1)) in 3D, Omega_thth in 2D. Falls back to the
// mean diagonal when a block is not positive definite.
template <int D>
double TranslationPrecision(const Eigen::Matrix<double, D, D>& omega_tt) {
  double trace_inv = 0.0;
  if (TraceOfInverseIfPositiveDefinite(omega_tt, &trace_inv) && trace_inv > 0.0)
    return D / trace_inv;
  return omega_tt.trace() / D;
}

inline double RotationPrecision3(const Eigen::Matrix3d& omega_rr) {
  double trace_inv = 0.0;
  if (TraceOfInverseIfPositiveDefinite(omega_rr, &trace_inv) && trace_inv > 0.0)
    return 3.0 / (2.0 * trace_inv);
  return omega_rr.trace() / 6.0;
}

}  // namespace cairn::internal
