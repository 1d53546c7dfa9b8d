// The ICP clouds of the registration (registration_steps.h): a frame's sampled depth as a source,
// and prepared as a target once it serves as a reference.
#include <utility>

#include "point_cloud_sampling.h"
#include "registration_steps.h"
#include "stage_clock.h"

namespace cairn::internal {

const std::vector<Eigen::Vector3d>& SourceCloud(ProcessedFrame& frame, bool landmarks,
                                                const OdometryOptions& options,
                                                OdometryStageTimes* times) {
  std::optional<std::vector<Eigen::Vector3d>>& cloud =
      landmarks ? frame.cache.landmark_cloud : frame.cache.cloud;
  if (!cloud) {
    const auto start = StageClock::now();
    cloud = SampleCloud(frame.frame, frame.valid, options.icp_pixel_stride,
                        landmarks ? &frame.clusters : nullptr, options.clusters.min_depth_m,
                        options.clusters.max_depth_m);
    times->icp += MillisecondsSince(start);
  }
  return *cloud;
}

const PointToPlaneTarget& TargetCloud(ProcessedFrame& frame, bool landmarks,
                                      const OdometryOptions& options, OdometryStageTimes* times) {
  std::optional<PointToPlaneTarget>& target =
      landmarks ? frame.cache.landmark_target : frame.cache.target;
  if (!target) {
    SourceCloud(frame, landmarks, options, times);
    const auto start = StageClock::now();
    std::optional<std::vector<Eigen::Vector3d>>& cloud =
        landmarks ? frame.cache.landmark_cloud : frame.cache.cloud;
    target.emplace(std::move(*cloud), options.icp.normal_neighbours, options.icp.boundary_ratio);
    cloud.reset();
    times->icp += MillisecondsSince(start);
  }
  return *target;
}

}  // namespace cairn::internal
