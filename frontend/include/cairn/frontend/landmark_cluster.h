#pragma once
// Landmark clusters (seed 000 Sect. 3.2): depth keypoints linked into clusters along
// depth-continuous segments; the intensity keypoints inside a cluster's boundary form the landmark.
#include <algorithm>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace cairn {

struct LandmarkCluster {
  int id = 0;  // index in the frame's cluster list
  // Indices into the frame's intensity FeatureSet (the landmark's keypoints; only ones with depth).
  std::vector<int> keypoints;
  // Indices into the frame's depth-image FeatureSet (the linked cluster members).
  std::vector<int> depth_members;
  // Boundary in pixels, counter-clockwise: the convex hull of the member depth keypoints
  // (ClusterConnectivity::kSegments), or of the members and the landmark's keypoints (kRegions,
  // whose keypoints fill the members' depth-continuous region).
  std::vector<cv::Point2f> boundary;
  Eigen::Vector3d centroid_camera = Eigen::Vector3d::Zero();  // mean of the keypoints' 3D points, m
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  // axis-aligned size in the camera frame, m
  // A region with fewer keypoints than a landmark needs
  // (DepthClusterOptions::min_cluster_keypoints, at least min_weak_cluster_keypoints): no landmark
  // of its own, kept so that a landmark of the other view can be found on it (an object seen small,
  // far, or cut off by the image border). The matching never associates two weak clusters; the
  // recall counts landmarks only; the odometry's statistics, its landmark ICP cloud and the
  // published keyframes leave them out.
  bool weak = false;
};

/// The landmark clusters (not weak) of a list.
inline int LandmarkCount(const std::vector<LandmarkCluster>& clusters) {
  return static_cast<int>(std::count_if(clusters.begin(), clusters.end(),
                                        [](const LandmarkCluster& c) { return !c.weak; }));
}

/// What clustering did with a frame's keypoints, for the stats and the seed's comparisons.
struct ClusteringReport {
  int depth_keypoints = 0;     // keypoints on the depth image
  int background_removed = 0;  // depth keypoints outside the working range (step 1)
  int linked = 0;              // depth keypoints that ended in a cluster
  int clusters = 0;            // every cluster returned, weak ones included
  int weak_clusters = 0;       // of those, weak (LandmarkCluster::weak)
  int keypoints_kept = 0;      // intensity keypoints inside some cluster (weak ones included)
  int keypoints_dropped =
      0;  // intensity keypoints outside every cluster (background, shadows, no depth)
};

}  // namespace cairn
