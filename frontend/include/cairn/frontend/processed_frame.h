#pragma once
// One frame as the odometry's steps produce it (visual_odometry.h): the sensor data it came from,
// the keypoints, depth keypoints and landmark clusters extracted from it, and its pose once it is
// registered. A value: each step fills its part once and hands the frame on.
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cairn/frontend/cluster_matching.h"
#include "cairn/frontend/depth_clusters.h"
#include "cairn/frontend/dsig.h"
#include "cairn/frontend/features.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/icp.h"
#include "cairn/frontend/landmark_cluster.h"
#include "cairn/graph/pose.h"

namespace cairn {

/// What registration builds from a frame once it serves as a reference or a source, kept with
/// the frame so that every later frame registered to it reuses it (the analogue of small_gicp's
/// target kd-tree). Filled by Register (registration.h) the first time it needs each part.
struct RegistrationCache {
  // ICP: the sampled cloud as a source; once the frame is a reference, the prepared target built
  // from it (the cloud moves into the target). landmark_*: only the points inside the clusters.
  std::optional<std::vector<Eigen::Vector3d>> cloud, landmark_cloud;
  std::optional<PointToPlaneTarget> target, landmark_target;
  // As a reference: the descriptor index over its registration keypoints.
  std::optional<DescriptorIndex> keypoint_index;
  // dSig (mode dsig, or the fallback): the features, and as a reference their index and ICP target.
  std::optional<DsigFeatures> dsig;
  std::optional<DsigIndex> dsig_index;
  std::optional<PointToPlaneTarget> dsig_target;
};

struct ProcessedFrame {
  // The sensor data the steps read (cv::Mat headers, shared with the caller's Frame): timestamp,
  // image, depth, validity, camera, source. No raw fringe or amplitude images, no ground truth.
  Frame frame;
  cv::Mat valid;        // frame.ValidMask()
  cv::Mat foreground;   // DepthForegroundMask (empty until a step needs it)
  FeatureSet features;  // intensity keypoints
  // Depth keypoints and landmark clusters (seed 000 Sect. 3.2): filled by the cluster step, on
  // keyframes and on every frame when the options or an observer ask for them (`clustered`).
  bool clustered = false;
  FeatureSet depth_features;
  std::vector<LandmarkCluster> clusters;
  ClusteringReport clustering;
  Pose3 T_world_camera;  // the odometry's estimate, once registered
  RegistrationCache cache;
};

}  // namespace cairn
