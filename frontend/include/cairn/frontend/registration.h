#pragma once
// Registration of one frame to a reference frame, one result type for every method: keypoint
// matches (every keypoint with depth, or the landmark clusters' matches, seed 000) or dSig
// signatures (seed 001) -> three-point RANSAC -> point-to-plane ICP. In the shape of small_gicp's
// RegistrationResult: the pose, its information, the inliers and how it ended.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/frontend/cluster_matching.h"
#include "cairn/frontend/processed_frame.h"
#include "cairn/graph/pose.h"

namespace cairn {

struct OdometryOptions;     // visual_odometry.h
struct OdometryStageTimes;  // visual_odometry.h

enum class RegistrationMethod {
  kKeypointRansac,  // every registration keypoint with depth, matched one by one
  kClusterRansac,   // the landmark clusters' keypoint matches
                    // (OdometryOptions::register_with_clusters)
  kDsig,            // dSig signatures on the depth image (mode dsig, or the keypoints' fallback)
};
const char* ToString(RegistrationMethod method);

enum class RegistrationTermination {
  kConverged,      // RANSAC found a pose with enough inliers (refined by ICP when it agreed)
  kTooFewMatches,  // fewer matches than RANSAC needs inliers
  kRansacFailed,   // RANSAC found no model
  kTooFewInliers,  // RANSAC's best model has fewer inliers than OdometryOptions::min_inliers
  kIcpFailed,      // dSig: ICP did not converge (dSig's RANSAC pose alone is not trusted)
};
const char* ToString(RegistrationTermination termination);

/// What the matching step produced on the way (the observers' material; registration does not
/// need it afterwards). Indices: a = the current frame's keypoints, b = the reference's.
struct RegistrationMatches {
  // The cluster association, when both frames have clusters; after AssociateClustersWithMotion,
  // the guided one (then `appearance_clusters` keeps the appearance-only association).
  std::optional<ClusterMatchResult> clusters;
  std::optional<ClusterMatchResult> appearance_clusters;
  // Single-keypoint matches (with depth on both sides), when they were matched.
  std::optional<std::vector<KeypointMatch>> single;
  // RANSAC's inliers as indices into clusters->AllMatches(), when it ran on those matches.
  std::optional<std::vector<int>> cluster_inliers;
};

struct RegistrationResult {
  RegistrationTermination termination = RegistrationTermination::kTooFewMatches;
  RegistrationMethod method = RegistrationMethod::kKeypointRansac;
  Pose3 T_reference_current;  // reference_point = T_reference_current * current_point
  // Information of T_reference_current, 6x6 in graph/'s tangent order [translation (1/m^2),
  // rotation (1/rad^2)], right perturbation (icp.h, IcpResult::information).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  int keypoint_matches = 0;  // correspondences given to RANSAC
  int inliers = 0;           // RANSAC's inliers
  int matched_clusters = 0;  // clusters associated (0 when a frame has none)
  bool refined_by_icp = false;
  // The reprojection refinement moved the pose (OdometryOptions::refine_with_reprojection), and
  // the RMS of the inliers' reprojection errors at its solution, px (0 when it did not run).
  bool refined_by_reprojection = false;
  double reprojection_rms_px = 0.0;
  // The registration leaves a direction unconstrained: its ICP found one (IcpResult::degenerate)
  // and no keypoint RANSAC pins it (dSig's pose only starts the ICP). `degenerate_direction` names
  // it (DescribeDirection; "" when not degenerate).
  bool degenerate = false;
  std::string degenerate_direction;
  // The depth alone leaves a direction open (the ICP's own flag) while the keypoints' inliers,
  // spread off a line (rigid_ransac.h), constrain it: a textured plane. Not a degeneracy.
  bool icp_degenerate = false;
  bool single_keypoints = false;  // cluster registration fell back to every keypoint
  std::string message;            // why it did not converge ("" when it did)
  // When dSig registered the frame after the keypoints failed: why the keypoints failed.
  std::string keypoint_message;
  RegistrationMatches matches;

  bool converged() const { return termination == RegistrationTermination::kConverged; }
  bool used_dsig() const { return method == RegistrationMethod::kDsig; }
};

/// Registers `current` to `reference` as options.mode says (dSig for kDsig; the keypoints
/// otherwise, dSig when they fail and options.dsig_fallback). Builds what it needs of either
/// frame's RegistrationCache once. Adds its stage times to *times.
RegistrationResult Register(ProcessedFrame& reference, ProcessedFrame& current,
                            const OdometryOptions& options, OdometryStageTimes* times);

/// The guided second pass of the cluster association with the registered motion
/// (MatchClustersWithMotion): replaces result->matches.clusters (the appearance-only one moves to
/// appearance_clusters), updates matched_clusters; RANSAC's cluster inlier indices no longer apply.
/// Nothing when the registration failed, there is no cluster association or the options turn it
/// off.
void AssociateClustersWithMotion(const ProcessedFrame& reference, const ProcessedFrame& current,
                                 const OdometryOptions& options, RegistrationResult* result,
                                 OdometryStageTimes* times);

/// The keypoints matched one by one for the registration: not the foreground's extra keypoints
/// (Keypoint::priority, there for the clusters); with_depth: only those with depth.
std::vector<int> RegistrationKeypoints(const FeatureSet& features, bool with_depth);

}  // namespace cairn
