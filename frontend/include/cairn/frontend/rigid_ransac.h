#pragma once
// Rigid transform from 3D-3D point pairs: OpenGV's threept_arun inside
// sac::Ransac<sac_problems::point_cloud::PointCloudSacProblem>, refined on the inliers.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/graph/pose.h"

namespace cairn {

struct RigidRansacOptions {
  double inlier_threshold_m = 0.02;  // point distance after the transform, metres, > 0
  int max_iterations = 500;          // sample draws at most, >= 1
  double probability = 0.999;        // of drawing one all-inlier sample, in (0, 1)
  int min_inliers = 6;               // fewer: failure ("too few inliers")
  // Seed of the sample draws: the same input, options and seed give the same result.
  unsigned int random_seed = 1;
};

enum class RansacTermination {
  kConverged,       // a model with enough inliers, spread off a line
  kTooFewPairs,     // fewer than 3 pairs
  kNonFinitePoint,  // a coordinate is NaN or infinite
  kCollinear,       // the points or the inliers leave the rotation about a line unobserved
  kNoModel,         // no sample gave a model
  kTooFewInliers,   // the best model has fewer than max(3, min_inliers) inliers
};
const char* ToString(RansacTermination termination);

struct RigidRansacResult {
  RansacTermination termination = RansacTermination::kTooFewPairs;
  Pose3 T_a_b;               // points_a[i] ~ T_a_b * points_b[i]
  std::vector<int> inliers;  // indices into the input pairs
  int iterations = 0;
  double inlier_rmse_m = 0.0;
  std::string message;  // why it did not converge ("2 pairs, need at least 3 non-collinear")

  bool converged() const { return termination == RansacTermination::kConverged; }
};

/// Never throws on degenerate data (fewer than 3 pairs, non-finite coordinates, identical points,
/// too few inliers, points or inliers collinear: spreading off their main axis by no more than the
/// inlier threshold, which leaves the rotation about it unobserved): it reports the failure. Throws
/// InputError for a size mismatch or invalid options (threshold <= 0, max_iterations < 1,
/// probability outside (0, 1)).
RigidRansacResult EstimateRigidTransformRansac(const std::vector<Eigen::Vector3d>& points_a,
                                               const std::vector<Eigen::Vector3d>& points_b,
                                               const RigidRansacOptions& options = {});

}  // namespace cairn
