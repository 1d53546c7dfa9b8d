#include "cairn/frontend/registration.h"

#include <string>
#include <utility>

#include "cairn/frontend/visual_odometry.h"
#include "registration_steps.h"

namespace cairn {

const char* ToString(RegistrationMethod method) {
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

const char* ToString(RegistrationTermination termination) {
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

RegistrationResult Register(ProcessedFrame& reference, ProcessedFrame& current,
                            const OdometryOptions& options, OdometryStageTimes* times) {
  if (options.mode == OdometryMode::kDsig)
    return internal::RegisterDsig(reference, current, options, times);
  return internal::WithDsigFallback(reference, current,
                                    internal::RegisterKeypoints(reference, current, options, times),
                                    options, times);
}

namespace internal {

RegistrationResult WithDsigFallback(ProcessedFrame& reference, ProcessedFrame& current,
                                    RegistrationResult keypoints, const OdometryOptions& options,
                                    OdometryStageTimes* times) {
  if (keypoints.converged() || !options.dsig_fallback) return keypoints;
  RegistrationResult dsig = RegisterDsig(reference, current, options, times);
  if (!dsig.converged()) {
    keypoints.message += "; dSig: " + dsig.message;
    return keypoints;
  }
  dsig.keypoint_message = keypoints.message;
  // The keypoint matching stays available to the observers.
  dsig.matched_clusters = keypoints.matched_clusters;
  dsig.matches.clusters = std::move(keypoints.matches.clusters);
  dsig.matches.single = std::move(keypoints.matches.single);
  return dsig;
}

}  // namespace internal

}  // namespace cairn
