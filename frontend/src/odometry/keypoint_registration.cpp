// The keypoint path of Register (registration.h): matches with depth on both sides -> three-point
// RANSAC -> point-to-plane ICP from the RANSAC pose -> the reprojection refinement.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "cairn/frontend/reprojection_refinement.h"
#include "cairn/frontend/rigid_ransac.h"
#include "point_pair_information.h"
#include "registration_steps.h"
#include "stage_clock.h"

namespace cairn {

std::vector<int> RegistrationKeypoints(const FeatureSet& f, bool with_depth) {
  std::vector<int> subset;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!f.keypoints[i].priority && (f.keypoints[i].has_depth || !with_depth))
      subset.push_back(static_cast<int>(i));
  return subset;
}

namespace internal {
namespace {

// Keypoint matches (index into current, index into reference) with depth on both sides. The
// clusters are matched when both frames have them (for the registration, the statistics and the
// observers); the registration uses every keypoint with depth unless register_with_clusters.
std::vector<KeypointMatch> Match(ProcessedFrame& reference, const ProcessedFrame& current,
                                 const OdometryOptions& options, RegistrationResult* result) {
  std::vector<KeypointMatch> matches;
  if (options.use_clusters && current.clustered && reference.clustered) {
    result->matches.clusters = MatchClusters(current.features, current.clusters, reference.features,
                                             reference.clusters, options.matching);
    result->matched_clusters = static_cast<int>(result->matches.clusters->clusters.size());
    if (options.register_with_clusters) matches = result->matches.clusters->AllMatches();
  }
  const bool with_clusters = options.use_clusters && options.register_with_clusters;
  if (!with_clusters || (options.single_keypoint_fallback &&
                         static_cast<int>(matches.size()) < options.min_inliers)) {
    result->single_keypoints = with_clusters;
    const std::vector<int> with_depth_current = RegistrationKeypoints(current.features, true);
    if (!reference.cache
             .keypoint_index)  // once per reference: every frame registered to it reuses it
      reference.cache.keypoint_index.emplace(reference.features,
                                             RegistrationKeypoints(reference.features, true),
                                             options.registration_flann_checks);
    matches = reference.cache.keypoint_index->Match(current.features, with_depth_current,
                                                    options.matching.ratio);
    result->matches.single = matches;
  }
  result->method = with_clusters && !result->single_keypoints ? RegistrationMethod::kClusterRansac
                                                              : RegistrationMethod::kKeypointRansac;
  return matches;
}

std::size_t LandmarkPoints(ProcessedFrame& frame, const OdometryOptions& options,
                           OdometryStageTimes* times) {
  return frame.cache.landmark_target ? frame.cache.landmark_target->size()
                                     : SourceCloud(frame, true, options, times).size();
}

// The median distance of the keypoint pairs under `T_reference_current`, metres.
double MedianPairDistance(const std::vector<Eigen::Vector3d>& points_reference,
                          const std::vector<Eigen::Vector3d>& points_current,
                          const Pose3& T_reference_current) {
  std::vector<double> d;
  d.reserve(points_current.size());
  for (std::size_t i = 0; i < points_current.size(); ++i)
    d.push_back((points_reference[i] - T_reference_current * points_current[i]).norm());
  if (d.empty()) return 0.0;
  auto middle = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), middle, d.end());
  return *middle;
}

// ICP on the depth clouds from the RANSAC pose. The result keeps the RANSAC estimate and its
// information when ICP fails, or when ICP's pose is both far from RANSAC's (more than 3 inlier
// thresholds or 0.05 rad) and rejected by RANSAC's inlier pairs (their median distance under it
// above the inlier threshold): a lock onto a wrong surface does both. A far ICP pose that the
// inliers accept is kept, because RANSAC's pose is coarse over long baselines (keypoint depth
// noise ~z^2); a near one is kept even when the inliers' 3D points are poor (blurred frames).
// docs/frontend_pipeline.md, "When ICP's pose is kept", has the measurements.
void RefineWithIcp(ProcessedFrame& reference, ProcessedFrame& current,
                   const OdometryOptions& options,
                   const std::vector<Eigen::Vector3d>& inliers_reference,
                   const std::vector<Eigen::Vector3d>& inliers_current, RegistrationResult* result,
                   OdometryStageTimes* times) {
  // On the landmark points (seed 000 Eq. 8) when both frames have enough of them.
  const std::size_t min_points = static_cast<std::size_t>(options.min_landmark_icp_points);
  const bool landmarks = options.use_clusters && options.register_with_clusters &&
                         options.icp_on_landmarks_only &&
                         LandmarkPoints(current, options, times) >= min_points &&
                         LandmarkPoints(reference, options, times) >= min_points;
  const std::vector<Eigen::Vector3d>& source = SourceCloud(current, landmarks, options, times);
  const PointToPlaneTarget& target = TargetCloud(reference, landmarks, options, times);
  const auto start = StageClock::now();
  const IcpResult icp = AlignPointToPlane(source, target, result->T_reference_current, options.icp);
  times->icp += MillisecondsSince(start);
  // An ICP stopped by its iteration limit has still lowered its cost from the RANSAC pose at
  // every round (a long baseline converges slowly): its iterate is used when it passes the check.
  if (!icp.converged() && icp.termination != IcpTermination::kMaxIterations) return;
  // A wrong surface both moves ICP away from the keypoints' estimate and moves their inliers
  // apart; ICP is kept when either stays: near RANSAC's pose, or the inliers still agree.
  const Pose3 change = result->T_reference_current.inverse() * icp.T_target_source;
  const bool near_keypoint_pose =
      change.translation.norm() <= 3.0 * options.ransac.inlier_threshold_m &&
      change.angle() <= 0.05;
  if (!near_keypoint_pose &&
      MedianPairDistance(inliers_reference, inliers_current, icp.T_target_source) >
          options.ransac.inlier_threshold_m)
    return;
  result->T_reference_current = icp.T_target_source;
  result->refined_by_icp = true;
  // A degenerate ICP constrains only some directions: the RANSAC inliers constrain the rest (its
  // step left them at the keypoints' pose), so the registration is not degenerate.
  result->icp_degenerate = icp.degenerate;
  result->information = icp.degenerate
                            ? Eigen::Matrix<double, 6, 6>(icp.information + result->information)
                            : icp.information;
}

// The pose refined on the inliers' reprojection errors in both images, with the pose's information
// so far (ICP's or RANSAC's) as the prior; the information stays the prior's. Nothing when the
// refinement does not converge.
void RefineWithReprojection(const ProcessedFrame& current, const OdometryOptions& options,
                            std::vector<Eigen::Vector3d> inliers_reference,
                            std::vector<Eigen::Vector3d> inliers_current,
                            RegistrationResult* result, OdometryStageTimes* times) {
  const auto start = StageClock::now();
  ReprojectionPairs pairs;
  pairs.points_a = std::move(inliers_reference);
  pairs.points_b = std::move(inliers_current);
  pairs.focal_x = current.frame.camera.fx;
  pairs.focal_y = current.frame.camera.fy;
  const ReprojectionRefinementResult refined = RefineByReprojection(
      pairs, result->T_reference_current, result->information, options.reprojection);
  times->reprojection += MillisecondsSince(start);
  if (!refined.converged) return;
  result->T_reference_current = refined.T_a_b;
  result->refined_by_reprojection = true;
  result->reprojection_rms_px = refined.rms_px;
}

}  // namespace

RegistrationResult RegisterKeypoints(ProcessedFrame& reference, ProcessedFrame& current,
                                     const OdometryOptions& options, OdometryStageTimes* times) {
  RegistrationResult result;
  auto start = StageClock::now();
  const std::vector<KeypointMatch> matches = Match(reference, current, options, &result);
  result.keypoint_matches = static_cast<int>(matches.size());
  times->match += MillisecondsSince(start);
  if (result.keypoint_matches < options.min_inliers) {
    result.termination = RegistrationTermination::kTooFewMatches;
    result.message = std::to_string(result.keypoint_matches) + " keypoint matches, need " +
                     std::to_string(options.min_inliers);
    return result;
  }
  start = StageClock::now();
  std::vector<Eigen::Vector3d> points_reference, points_current;
  for (const KeypointMatch& m : matches) {
    points_current.push_back(
        current.features.keypoints[static_cast<std::size_t>(m.a)].point_camera);
    points_reference.push_back(
        reference.features.keypoints[static_cast<std::size_t>(m.b)].point_camera);
  }
  const RigidRansacResult ransac =
      EstimateRigidTransformRansac(points_reference, points_current, options.ransac);
  times->ransac += MillisecondsSince(start);
  result.inliers = static_cast<int>(ransac.inliers.size());
  if (result.matches.clusters && !result.matches.single)
    result.matches.cluster_inliers = ransac.inliers;
  if (!ransac.converged()) {
    result.termination = RegistrationTermination::kRansacFailed;
    result.message = "RANSAC: " + ransac.message;
    return result;
  }
  if (result.inliers < options.min_inliers) {
    result.termination = RegistrationTermination::kTooFewInliers;
    result.message = std::to_string(result.inliers) + " RANSAC inliers, need " +
                     std::to_string(options.min_inliers);
    return result;
  }
  result.termination = RegistrationTermination::kConverged;
  result.T_reference_current = ransac.T_a_b;
  std::vector<Eigen::Vector3d> inlier_points, inlier_reference;
  for (int i : ransac.inliers) {
    inlier_points.push_back(points_current[static_cast<std::size_t>(i)]);
    inlier_reference.push_back(points_reference[static_cast<std::size_t>(i)]);
  }
  result.information =
      PointPairInformation(inlier_points, std::max(ransac.inlier_rmse_m, options.icp.min_sigma_m));
  if (options.refine_with_icp)
    RefineWithIcp(reference, current, options, inlier_reference, inlier_points, &result, times);
  if (options.refine_with_reprojection)
    RefineWithReprojection(current, options, std::move(inlier_reference), std::move(inlier_points),
                           &result, times);
  return result;
}

}  // namespace internal
}  // namespace cairn
