#pragma once
// The steps inside Register (registration.h): the reference's and the source's ICP clouds, the
// keypoint path and the dSig path. Internal.
#include "cairn/frontend/registration.h"
#include "cairn/frontend/visual_odometry.h"

namespace cairn::internal {

/// The frame's ICP cloud (every icp_pixel_stride-th valid pixel, or only those inside the
/// landmark clusters), sampled once into frame.cache.
const std::vector<Eigen::Vector3d>& SourceCloud(ProcessedFrame& frame, bool landmarks,
                                                const OdometryOptions& options,
                                                OdometryStageTimes* times);
/// The frame's cloud prepared as an ICP target, built once into frame.cache; the sampled cloud
/// moves into it (a reference is never a source again).
const PointToPlaneTarget& TargetCloud(ProcessedFrame& frame, bool landmarks,
                                      const OdometryOptions& options, OdometryStageTimes* times);

/// Keypoint (or cluster) matches -> RANSAC -> ICP on the depth clouds.
RegistrationResult RegisterKeypoints(ProcessedFrame& reference, ProcessedFrame& current,
                                     const OdometryOptions& options, OdometryStageTimes* times);
/// dSig matches -> RANSAC -> ICP on the downsampled clouds (seed 001).
RegistrationResult RegisterDsig(ProcessedFrame& reference, ProcessedFrame& current,
                                const OdometryOptions& options, OdometryStageTimes* times);

/// `keypoints` (RegisterKeypoints' result) when it converged or dSig is off; otherwise dSig's
/// registration when it converges (the keypoint matching kept for the observers), else `keypoints`
/// with dSig's message appended.
RegistrationResult WithDsigFallback(ProcessedFrame& reference, ProcessedFrame& current,
                                    RegistrationResult keypoints, const OdometryOptions& options,
                                    OdometryStageTimes* times);

}  // namespace cairn::internal
