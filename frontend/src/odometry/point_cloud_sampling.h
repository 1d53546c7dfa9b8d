#pragma once
// Point clouds for ICP from a frame's depth: every `stride`-th valid pixel, optionally only inside
// the landmark clusters' boundaries (seed 000 Eq. 8: ICP on the landmark points). Internal.
#include <vector>

#include <Eigen/Core>

#include "cairn/frontend/frame.h"
#include "cairn/frontend/landmark_cluster.h"

namespace cairn::internal {

std::vector<Eigen::Vector3d> SampleCloud(const Frame& frame, const cv::Mat& valid, int stride,
                                         const std::vector<LandmarkCluster>* clusters_only,
                                         float min_depth_m, float max_depth_m);

}  // namespace cairn::internal
