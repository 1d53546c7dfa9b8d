#pragma once
// Cluster matching (seed 000 Sect. 3.2.2, "Matching of clusters"): approximate nearest neighbours
// over descriptors with a kd-tree (Best-Bin-First, OpenCV's FLANN; LSH for binary descriptors),
// Lowe's ratio test, and the seed's rule: two clusters are the same landmark when at least three
// keypoints match between them. Keypoint matches that disagree with their cluster's association are
// dropped. By default the ratio test runs within candidate cluster pairs and a pair's votes must
// agree with a rigid motion (ClusterMatchOptions), the seed's use of the clusters against
// similar-looking features.
#include <memory>
#include <vector>

#include "cairn/frontend/camera.h"
#include "cairn/frontend/features.h"
#include "cairn/frontend/landmark_cluster.h"
#include "cairn/graph/pose.h"

namespace cairn {

struct ClusterMatchOptions {
  float ratio = 0.8F;            // Lowe's ratio test on the two nearest neighbours, (0, 1]
  int min_keypoint_matches = 3;  // the seed's rule for a cluster association, >= 1
  int flann_checks = 64;         // leaves visited by Best-Bin-First, >= 1
  bool mutual_clusters = true;   // cluster b's best partner must be cluster a as well
  // The seed's use of the cluster association against similar-looking features on other
  // landmarks: the ratio test runs within each candidate pair of clusters (keypoints of cluster a
  // against those of cluster b only), so a texture repeated on another object does not make a
  // keypoint ambiguous. Candidate pairs are those that at least candidate_min_votes nearest
  // neighbours (over every clustered keypoint, no ratio test) link. false = one ratio test over
  // every clustered keypoint of view b (the votes are its matches).
  bool ratio_within_cluster_pairs = true;
  int candidate_min_votes = 2;
  // The votes of a cluster pair are its keypoint matches that agree with a rigid motion: a
  // landmark moves rigidly between the views, so the 3D distance between two of its matched
  // keypoints is the same in both; a match is kept when its distances to at least
  // min_keypoint_matches - 1 other matches of the pair agree within rigid_check_threshold_m +
  // rigid_check_relative * distance (metres and a fraction of the distance, >= 0). A match to a
  // similar texture elsewhere does not. rigid_check_threshold_m 0 = off.
  double rigid_check_threshold_m = 0.015;
  double rigid_check_relative = 0.05;
};

struct KeypointMatch {
  int a = -1;             // index into feature set a
  int b = -1;             // index into feature set b
  float distance = 0.0F;  // descriptor distance as the matcher reports it, >= 0 (smaller = closer)
};

struct ClusterMatch {
  int cluster_a = -1;
  int cluster_b = -1;
  std::vector<KeypointMatch> matches;  // the keypoint matches that support the association
};

struct ClusterMatchResult {
  std::vector<ClusterMatch> clusters;
  int candidate_matches =
      0;  // keypoint matches that passed the ratio test (within the pairs tried)
  int dropped_disagreeing = 0;  // matches whose clusters are not associated with each other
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

/// The second pass of the cluster matching, once the registration knows the motion between the
/// views (guided matching, as ORB-SLAM's search by projection): every clustered keypoint of view a
/// is moved into view b (T_b_a), and its match is sought only among the clustered keypoints of b
/// near where it must appear. The associations of the appearance-only pass (MatchClusters) stand
/// when at least min_keypoint_matches of their matches land where the motion puts them (their
/// other matches are dropped) or the motion moves the one cluster onto the other, and are dropped
/// otherwise (a similar texture on another landmark); the clusters of a left over are matched
/// again this way (against the clusters of b left over, or every cluster of b with
/// share_clusters_of_b), within a window small enough that keypoints a repeated texture made
/// ambiguous match again, and associated by the seed's rule (at least min_keypoint_matches
/// keypoint matches, mutual best partners).
struct GuidedClusterMatchOptions {
  // A keypoint of b is a candidate when its projection lies within window_px of the predicted
  // projection (both undistorted, PinholeCamera::Project: keypoint detection and the registration
  // each add about a pixel) and its depth within depth_tolerance_m + depth_tolerance_per_m2 * z^2
  // of the predicted depth (depth noise and quantisation grow with z^2). Pixels, metres and
  // metres per m^2, > 0.
  float window_px = 4.0F;
  // An appearance association whose keypoint matches the motion does not confirm still stands
  // when the motion moves at least min_keypoint_matches keypoints of cluster a within this many
  // pixels of keypoints of cluster b (the right landmark, matched a checkerboard square off).
  float overlap_window_px = 12.0F;
  double depth_tolerance_m = 0.02;
  double depth_tolerance_per_m2 = 0.01;
  // Lowe's ratio test among the candidates in the window (a lone candidate passes); 1 = the
  // nearest descriptor in the window. In (0, 1]. Within a window of a few pixels the candidates are
  // mostly the same corner found at another scale or orientation, so a ratio below 1 only loses
  // matches.
  float ratio = 1.0F;
  // A candidate's descriptor distance may be at most max_distance_factor times the median
  // distance of the appearance pass's matches (the distance of a right match in these two views),
  // when that pass has at least 5 matches. 0 = no limit.
  float max_distance_factor = 2.0F;
  int min_keypoint_matches = 3;  // the seed's rule for a cluster association
  bool mutual_clusters = true;
  // One object may be several clusters in view a (faces cut apart by creases, a shadow across it)
  // and one in view b: the clusters of a left over are matched against the keypoints of every
  // cluster of b, also those already associated (a keypoint of b still supports one association
  // only), and an association with a cluster of b that another association holds needs only the
  // votes (mutual_clusters applies among the clusters of b still free). false = one to one. The
  // seed's clusters are "a portion of a true landmark". Sharing relies on the neck split
  // (DepthClusterOptions::region_neck_px): a cluster of b that merges two objects takes the
  // clusters of both.
  bool share_clusters_of_b = true;
};

/// Guided cluster matching (see GuidedClusterMatchOptions): `T_b_a` maps points of view a's camera
/// into view b's (the registration's estimate), `camera_b` projects them; `appearance` is the
/// result of MatchClusters on the same clusters (its matches that agree with the motion are kept
/// as votes). Only keypoints with depth take part. Throws InputError when the descriptor types
/// differ or a cluster names a keypoint out of range.
ClusterMatchResult MatchClustersWithMotion(const FeatureSet& features_a,
                                           const std::vector<LandmarkCluster>& clusters_a,
                                           const FeatureSet& features_b,
                                           const std::vector<LandmarkCluster>& clusters_b,
                                           const Pose3& T_b_a, const PinholeCamera& camera_b,
                                           const ClusterMatchResult& appearance,
                                           const GuidedClusterMatchOptions& options = {});

/// The approximate nearest-neighbour index (OpenCV FLANN: randomised kd-trees for float
/// descriptors, LSH for binary ones) over a subset of one view's descriptors, built on
/// construction: build it once for a view that many others are matched against (the odometry's
/// keyframe). Keeps its own copy of the indexed descriptor rows; the FeatureSet is not referenced
/// afterwards. Movable, not copyable, not thread-safe (FLANN's matcher keeps state).
class DescriptorIndex {
 public:
  /// `subset`: the indices into features to index (empty = none); `flann_checks`: leaves visited by
  /// Best-Bin-First per query. Throws InputError when the keypoint and descriptor counts differ or
  /// an index is out of range.
  explicit DescriptorIndex(const FeatureSet& features, std::vector<int> subset = {},
                           int flann_checks = 64);
  DescriptorIndex(DescriptorIndex&&) noexcept;
  DescriptorIndex& operator=(DescriptorIndex&&) noexcept;
  ~DescriptorIndex();

  std::size_t size() const;  // descriptors indexed

  /// Ratio-test matches of the keypoints `subset_a` of features_a (empty = none) against the
  /// indexed ones: a = index into features_a, b = index into the indexed view's features. Throws
  /// InputError when the descriptor types differ or an index is out of range.
  std::vector<KeypointMatch> Match(const FeatureSet& features_a, const std::vector<int>& subset_a,
                                   float ratio = 0.8F) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Single-keypoint matching, the seed's baseline: ratio-test matches between the given keypoint
/// subsets (indices; empty = all keypoints), without clusters. Builds a DescriptorIndex over
/// subset_b for this call only.
std::vector<KeypointMatch> MatchKeypoints(const FeatureSet& features_a,
                                          const std::vector<int>& subset_a,
                                          const FeatureSet& features_b,
                                          const std::vector<int>& subset_b, float ratio = 0.8F,
                                          int flann_checks = 64);

}  // namespace cairn
