#pragma once
// Depth-based clustering of keypoints into landmark clusters (seed 000 Sect. 3.2.1 steps 1-4,
// Eqs. 4-7, and Sect. 3.2.2).
#include <vector>

#include "cairn/frontend/features.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/landmark_cluster.h"

namespace cairn {

struct DepthClusterOptions {
  // Step 1: background subtraction, the sensor's working range (metres).
  float min_depth_m = 0.3F;
  float max_depth_m = 4.0F;
  // Further fields (Canny-Deriche parameters, search window, depth-step threshold along a segment,
  // minimum connections per member, minimum cluster size) are defined by the implementation.
  int min_connections = 2;
  int min_cluster_keypoints = 3;  // intensity keypoints needed for a landmark
};

/// Clusters `depth_features` (detected on DepthToGrey of the frame) and assigns the intensity
/// keypoints inside each cluster boundary. Keypoints outside every cluster are dropped and counted.
/// Throws InputError for an empty frame or mismatched image sizes.
std::vector<LandmarkCluster> ClusterLandmarks(const Frame& frame, const FeatureSet& depth_features,
                                              const FeatureSet& intensity_features,
                                              const DepthClusterOptions& options = {},
                                              ClusteringReport* report = nullptr);

}  // namespace cairn
