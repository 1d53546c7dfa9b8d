// The dSig path of Register (registration.h, seed 001): signatures on the depth image -> greedy
// lowest-EMD matches -> RANSAC -> ICP on the downsampled clouds.
#include <string>
#include <vector>

#include "cairn/frontend/rigid_ransac.h"
#include "registration_steps.h"
#include "stage_clock.h"

namespace cairn::internal {
namespace {

const DsigFeatures& Dsig(ProcessedFrame& frame, const OdometryOptions& options,
                         OdometryStageTimes* times) {
  if (!frame.cache.dsig) {
    const auto start = StageClock::now();
    frame.cache.dsig =
        ComputeDsig(frame.frame.depth, frame.valid, frame.frame.camera, options.dsig);
    times->detect_depth += MillisecondsSince(start);
  }
  return *frame.cache.dsig;
}

}  // namespace

RegistrationResult RegisterDsig(ProcessedFrame& reference, ProcessedFrame& current,
                                const OdometryOptions& options, OdometryStageTimes* times) {
  RegistrationResult result;
  result.method = RegistrationMethod::kDsig;
  const DsigFeatures& a = Dsig(current, options, times);
  const DsigFeatures& b = Dsig(reference, options, times);
  auto start = StageClock::now();
  if (!reference.cache.dsig_index) reference.cache.dsig_index.emplace(b);  // once per reference
  const std::vector<KeypointMatch> matches =
      MatchDsig(a, *reference.cache.dsig_index, options.dsig);
  times->match += MillisecondsSince(start);
  result.keypoint_matches = static_cast<int>(matches.size());
  if (result.keypoint_matches < options.dsig_ransac.min_inliers) {
    result.termination = RegistrationTermination::kTooFewMatches;
    result.message = std::to_string(matches.size()) + " dSig matches";
    return result;
  }
  std::vector<Eigen::Vector3d> points_reference, points_current;
  for (const KeypointMatch& m : matches) {
    points_current.push_back(a.points[static_cast<std::size_t>(m.a)]);
    points_reference.push_back(b.points[static_cast<std::size_t>(m.b)]);
  }
  start = StageClock::now();
  const RigidRansacResult ransac =
      EstimateRigidTransformRansac(points_reference, points_current, options.dsig_ransac);
  times->ransac += MillisecondsSince(start);
  result.inliers = static_cast<int>(ransac.inliers.size());
  if (!ransac.converged()) {
    result.termination = RegistrationTermination::kRansacFailed;
    result.message = "dSig RANSAC: " + ransac.message;
    return result;
  }
  start = StageClock::now();
  if (!reference.cache.dsig_target)
    reference.cache.dsig_target.emplace(b.cloud, options.dsig_icp.normal_neighbours,
                                        options.dsig_icp.boundary_ratio);
  const IcpResult icp =
      AlignPointToPlane(a.cloud, *reference.cache.dsig_target, ransac.T_a_b, options.dsig_icp);
  times->icp += MillisecondsSince(start);
  if (!icp.converged()) {
    result.termination = RegistrationTermination::kIcpFailed;
    result.message = "dSig ICP: " + icp.message;
    return result;
  }
  result.termination = RegistrationTermination::kConverged;
  result.refined_by_icp = true;
  result.T_reference_current = icp.T_target_source;
  result.information = icp.information;
  result.degenerate = icp.degenerate;
  if (icp.degenerate) result.degenerate_direction = DescribeDirection(icp.weakest_direction);
  return result;
}

}  // namespace cairn::internal
