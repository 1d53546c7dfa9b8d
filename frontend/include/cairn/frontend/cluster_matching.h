#pragma once
// Cluster matching (seed 000 Sect. 3.3): approximate nearest neighbours over descriptors with a
// kd-tree (Best-Bin-First, OpenCV's FLANN; LSH for binary descriptors), Lowe's ratio test, and the
// seed's rule: two clusters are the same landmark when at least three keypoints match between them.
// Keypoint matches that disagree with their cluster's association are dropped.
#include <vector>

#include "cairn/frontend/features.h"
#include "cairn/frontend/landmark_cluster.h"

namespace cairn {

struct ClusterMatchOptions {
  float ratio = 0.8F;                // Lowe's ratio test on the two nearest neighbours
  int min_keypoint_matches = 3;      // the seed's rule for a cluster association
  int flann_checks = 64;             // leaves visited by Best-Bin-First
  bool mutual_clusters = true;       // cluster b's best partner must be cluster a as well
};

struct KeypointMatch {
  int a = -1;  // index into feature set a
  int b = -1;  // index into feature set b
  float distance = 0.0F;
};

struct ClusterMatch {
  int cluster_a = -1;
  int cluster_b = -1;
  std::vector<KeypointMatch> matches;  // the keypoint matches that support the association
};

struct ClusterMatchResult {
  std::vector<ClusterMatch> clusters;
  int candidate_matches = 0;     // keypoint matches that passed the ratio test
  int dropped_disagreeing = 0;   // matches whose clusters are not associated with each other
  // All supporting keypoint matches of `clusters`, concatenated (the input of the relative pose).
  std::vector<KeypointMatch> AllMatches() const;
};

/// Matches the keypoints of `clusters_a` against those of `clusters_b` (only clustered keypoints
/// take part). Descriptor types must agree (throws InputError otherwise).
ClusterMatchResult MatchClusters(const FeatureSet& features_a,
                                 const std::vector<LandmarkCluster>& clusters_a,
                                 const FeatureSet& features_b,
                                 const std::vector<LandmarkCluster>& clusters_b,
                                 const ClusterMatchOptions& options = {});

/// Single-keypoint matching, the seed's baseline: ratio-test matches between the given keypoint
/// subsets (indices; empty = all keypoints), without clusters.
std::vector<KeypointMatch> MatchKeypoints(const FeatureSet& features_a, const std::vector<int>& subset_a,
                                          const FeatureSet& features_b, const std::vector<int>& subset_b,
                                          float ratio = 0.8F, int flann_checks = 64);

}  // namespace cairn
