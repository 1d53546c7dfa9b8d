#include "cairn/frontend/registration.h"

#include <string>
#include <utility>

#include "cairn/frontend/visual_odometry.h"
#include "point_cloud_sampling.h"
#include "registration_steps.h"
#include "stage_clock.h"

namespace cairn {

const char* RegistrationMethodName(RegistrationMethod method) {
  switch (method) {
    case RegistrationMethod::kKeypointRansac:
      return "keypoint_ransac";
    case RegistrationMethod::kClusterRansac:
      return "cluster_ransac";
    case RegistrationMethod::kDsig:
      return "dsig";
  }
  return "unknown";
}

const char* RegistrationTerminationName(RegistrationTermination termination) {
  switch (termination) {
    case RegistrationTermination::kConverged:
      return "converged";
    case RegistrationTermination::kTooFewMatches:
      return "too_few_matches";
    case RegistrationTermination::kRansacFailed:
      return "ransac_failed";
    case RegistrationTermination::kTooFewInliers:
      return "too_few_inliers";
    case RegistrationTermination::kIcpFailed:
      return "icp_failed";
  }
  return "unknown";
}

std::vector<int> RegistrationKeypoints(const FeatureSet& f, bool with_depth) {
  std::vector<int> subset;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!f.keypoints[i].priority && (f.keypoints[i].has_depth || !with_depth)) subset.push_back(static_cast<int>(i));
  return subset;
}

RegistrationResult Register(ProcessedFrame& reference, ProcessedFrame& current, const OdometryOptions& options,
                            OdometryStageTimes* times) {
  if (options.mode == OdometryMode::kDsig) return internal::RegisterDsig(reference, current, options, times);
  RegistrationResult keypoints = internal::RegisterKeypoints(reference, current, options, times);
  if (keypoints.converged() || !options.dsig_fallback) return keypoints;
  RegistrationResult dsig = internal::RegisterDsig(reference, current, options, times);
  if (!dsig.converged()) {
    keypoints.failure += "; dSig: " + dsig.failure;
    return keypoints;
  }
  dsig.keypoint_failure = keypoints.failure;
  // The keypoint matching stays available to the observers.
  dsig.matched_clusters = keypoints.matched_clusters;
  dsig.matches.clusters = std::move(keypoints.matches.clusters);
  dsig.matches.single = std::move(keypoints.matches.single);
  return dsig;
}

void AssociateClustersWithMotion(const ProcessedFrame& reference, const ProcessedFrame& current,
                                 const OdometryOptions& options, RegistrationResult* result,
                                 OdometryStageTimes* times) {
  if (!options.guided_cluster_matching || !result->converged() || !result->matches.clusters) return;
  const auto start = internal::StageClock::now();
  ClusterMatchResult guided = MatchClustersWithMotion(
      current.features, current.clusters, reference.features, reference.clusters, result->T_reference_current,
      reference.frame.camera, *result->matches.clusters, options.guided_matching);
  result->matches.appearance_clusters = std::move(result->matches.clusters);
  result->matched_clusters = static_cast<int>(guided.clusters.size());
  result->matches.clusters = std::move(guided);
  result->matches.cluster_inliers.reset();
  times->match += internal::MillisecondsSince(start);
}

namespace internal {

const std::vector<Eigen::Vector3d>& SourceCloud(ProcessedFrame& frame, bool landmarks, const OdometryOptions& options,
                                                OdometryStageTimes* times) {
  std::optional<std::vector<Eigen::Vector3d>>& cloud = landmarks ? frame.cache.landmark_cloud : frame.cache.cloud;
  if (!cloud) {
    const auto start = StageClock::now();
    cloud = SampleCloud(frame.frame, frame.valid, options.icp_pixel_stride, landmarks ? &frame.clusters : nullptr,
                        options.clusters.min_depth_m, options.clusters.max_depth_m);
    times->icp += MillisecondsSince(start);
  }
  return *cloud;
}

const PointToPlaneTarget& TargetCloud(ProcessedFrame& frame, bool landmarks, const OdometryOptions& options,
                                      OdometryStageTimes* times) {
  std::optional<PointToPlaneTarget>& target = landmarks ? frame.cache.landmark_target : frame.cache.target;
  if (!target) {
    SourceCloud(frame, landmarks, options, times);
    const auto start = StageClock::now();
    std::optional<std::vector<Eigen::Vector3d>>& cloud = landmarks ? frame.cache.landmark_cloud : frame.cache.cloud;
    target.emplace(std::move(*cloud), options.icp.normal_neighbours, options.icp.boundary_ratio);
    cloud.reset();
    times->icp += MillisecondsSince(start);
  }
  return *target;
}

}  // namespace internal
}  // namespace cairn
