#pragma once
// Checks and repairs of information (inverse covariance) matrices.
//
// Information matrices in Cairn are in the tangent order of pose.h ([translation, rotation]) and
// must be symmetric positive semi-definite (PSD). Some public datasets violate this (cubicle.g2o
// has indefinite 6x6 matrices with large translation-rotation cross terms); readers repair them
// with RepairToPositiveSemiDefinite.
//
// Instantiated for N = 3 (Pose2) and N = 6 (Pose3).

#include <Eigen/Core>

namespace cairn {

// Replaces `m` by the nearest (in Frobenius norm) symmetric PSD matrix.
//
// Steps: `m` is first symmetrised, m <- (m + m^T) / 2. If then some eigenvalue is below
// -1e-12 * max|eigenvalue|, `m` is replaced by V * max(Lambda, 0) * V^T from its eigendecomposition
// (Eigen::SelfAdjointEigenSolver), i.e. every negative eigenvalue is set to 0, and the result is
// made exactly symmetric. Otherwise `m` is left symmetrised and unchanged otherwise (eigenvalues
// that are negative only by round-off are kept, so a PSD matrix passes through bit-exactly).
//
// Returns true if the matrix had to change beyond symmetrisation by round-off: some eigenvalue
// was below the tolerance above, or some |m(i,j) - m(j,i)| exceeded 1e-12 * max|m(k,l)|.
// Returns false for a symmetric PSD matrix (and for the zero matrix).
//
// Preconditions: every entry of `m` is finite (not checked; NaN entries give an unspecified
// result). The repaired matrix is typically singular, so a Cholesky (LLT) factorisation of it can
// fail; use LDLT or an eigendecomposition for square roots.
template <int N>
bool RepairToPositiveSemiDefinite(Eigen::Matrix<double, N, N>& m);

// True if `m` is symmetric and PSD within a relative tolerance: every |m(i,j) - m(j,i)| is at
// most relative_tolerance * max|m(k,l)| and every eigenvalue of the symmetric part is at least
// -relative_tolerance * max|eigenvalue|. The zero matrix is PSD. False if any entry is NaN or
// infinite.
template <int N>
bool IsPositiveSemiDefinite(const Eigen::Matrix<double, N, N>& m, double relative_tolerance = 1e-9);

struct Pose3;

// The information of T_a_c = T_a_b * T_b_c from those of its two parts (independent errors, first
// order, the right perturbation of pose.h): covariance_ac = J covariance_ab J^T + covariance_bc
// with J = [[R_bc^T, -R_bc^T [t_bc]x], [0, R_bc^T]]. A direction an information leaves
// unconstrained (eigenvalue below 1e-12 of its largest) is unconstrained in the result too.
Eigen::Matrix<double, 6, 6> ComposedInformation(const Eigen::Matrix<double, 6, 6>& information_ab,
                                                const Pose3& T_b_c,
                                                const Eigen::Matrix<double, 6, 6>& information_bc);

extern template bool RepairToPositiveSemiDefinite<3>(Eigen::Matrix<double, 3, 3>&);
extern template bool RepairToPositiveSemiDefinite<6>(Eigen::Matrix<double, 6, 6>&);
extern template bool IsPositiveSemiDefinite<3>(const Eigen::Matrix<double, 3, 3>&, double);
extern template bool IsPositiveSemiDefinite<6>(const Eigen::Matrix<double, 6, 6>&, double);

}  // namespace cairn
