#pragma once
// A frame's keypoints and clusters and its matches to its reference keyframe,
// for drawing (`cairn landmarks`, the recall bench's dumps): an observer of the odometry
// (odometry_observer.h). While attached, every frame gets its landmark clusters.
#include <vector>

#include "cairn/frontend/cluster_matching.h"
#include "cairn/frontend/depth_clusters.h"
#include "cairn/frontend/features.h"
#include "cairn/frontend/landmark_cluster.h"
#include "cairn/frontend/odometry_observer.h"

namespace cairn {

struct OdometryFrameDetail {
  FeatureSet features;
  FeatureSet depth_features;
  std::vector<LandmarkCluster> clusters;
  ClusteringReport clustering;
  int reference_keyframe = -1;         // id of the keyframe matched against (-1: none)
  ClusterMatchResult cluster_matches;  // a = this frame, b = the reference keyframe
  // Indices into cluster_matches.AllMatches() that agree with the registration: RANSAC's inliers
  // when it ran on the cluster matches (register_with_clusters), otherwise the matches whose 3D
  // points the registered pose brings within inlier_threshold_m. Empty when the registration to
  // the keyframe failed.
  std::vector<int> inlier_matches;
};

class FrameDetailObserver : public OdometryObserver {
 public:
  /// inlier_threshold_m: OdometryOptions::ransac.inlier_threshold_m of the odometry observed.
  explicit FrameDetailObserver(double inlier_threshold_m)
      : inlier_threshold_m_(inlier_threshold_m) {}

  bool WantsClusters() const override { return true; }
  void OnFrame(const OdometryStep& step) override;
  const OdometryFrameDetail& Last() const { return last_; }  // of the last frame observed

 private:
  double inlier_threshold_m_;
  OdometryFrameDetail last_;
};

}  // namespace cairn
