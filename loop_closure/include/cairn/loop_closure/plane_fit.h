#pragma once
// A robust plane through 3D points with known depth noise: total least squares (the smallest
// eigenvector of the weighted scatter), reweighted with Tukey's biweight on the residuals
// normalised by each point's noise and by their robust spread (MAD) while that is larger, a few
// iterations from the unweighted fit.
#include <vector>

#include <Eigen/Core>

namespace cairn {

struct PlaneFitOptions {
  int iterations = 8;          // reweighting passes after the unweighted fit, >= 0
  double tukey_c = 4.685;      // Tukey's constant on normalised residuals (95 % efficiency)
  double inlier_sigmas = 3.0;  // an inlier's |residual| / sigma is at most this
};

struct PlaneFit {
  bool valid = false;                                  // at least 3 points, not all on a line
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // weighted, on the plane
  double inlier_fraction = 0.0;                        // share of the points within inlier_sigmas
  double inlier_rms_m = 0.0;                           // RMS distance of the inliers, metres
};

/// Fits n . p = n . centroid to `points` (metres) with per-point noise `sigma_m` (metres along
/// the normal, > 0; one entry per point). The normal's sign is left as the eigen solver gives it.
PlaneFit FitPlaneRobust(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<double>& sigma_m, const PlaneFitOptions& options = {});

}  // namespace cairn
