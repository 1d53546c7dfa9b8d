#pragma once
// Point-to-plane ICP with a maximum association distance d_max (seed 000 Eq. 8, seed 002 Sect. 4.1),
// nearest neighbours from nanoflann, and an information matrix from the normal equations.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/graph/pose.h"

namespace cairn {

struct IcpOptions {
  double max_correspondence_distance_m = 0.05;  // d_max
  int max_iterations = 30;
  double translation_tolerance_m = 1e-5;  // stop when the update is smaller
  double rotation_tolerance_rad = 1e-5;
  int normal_neighbours = 8;              // k nearest target points for each normal
  int min_correspondences = 12;
  // A direction of the 6x6 Hessian is unconstrained (aperture problem, seed 002 Sect. 4.2.2) when its
  // eigenvalue is below this fraction of the largest.
  double degeneracy_ratio = 1e-4;
  // Floor of the residual standard deviation used for the information, metres (sensor noise).
  double min_sigma_m = 0.002;
};

struct IcpResult {
  bool converged = false;
  Pose3 T_target_source;  // target_point ~ T_target_source * source_point
  int iterations = 0;
  int correspondences = 0;
  double rmse_m = 0.0;  // point-to-plane residual RMS at the solution
  // Information of T_target_source in graph/'s tangent order [translation, rotation]: J^T J / sigma^2
  // at the solution (sigma from the residuals, at least min_sigma_m).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  // Eigenvalues of the Hessian J^T J, ascending; `degenerate` when the smallest is below
  // degeneracy_ratio of the largest. `failure` says why not converged.
  Eigen::Matrix<double, 6, 1> hessian_eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  bool degenerate = false;
  std::string failure;
};

/// Aligns `source` to `target` from `T_target_source_guess`. Normals are estimated on the target.
/// Never throws on degenerate data (reports it); empty clouds give converged = false.
IcpResult AlignPointToPlane(const std::vector<Eigen::Vector3d>& source,
                            const std::vector<Eigen::Vector3d>& target,
                            const Pose3& T_target_source_guess, const IcpOptions& options = {});

}  // namespace cairn
