#pragma once
// Recall of landmark matching against synthetic ground truth (FrameTruth: object ids and true
// poses, beside each Frame), as seed 000 defines it: matched clusters / clusters in the overlap of
// two views, and the same for single keypoints (the seed: 85 % for clusters, 42 % for single SIFT
// keypoints).
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cairn/frontend/cluster_matching.h"
#include "cairn/frontend/features.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/frame_truth.h"
#include "cairn/frontend/landmark_cluster.h"

namespace cairn::evaluation {

struct RecallCounts {
  int in_overlap = 0;         // items of view a that are visible in view b
  int matched_correctly = 0;  // of those, matched to the right item of view b
  int matched_wrongly = 0;    // matches (of any item of a) to a wrong item of b
  double Recall() const {
    return in_overlap > 0 ? static_cast<double>(matched_correctly) / in_overlap : 0.0;
  }
  double Precision() const {
    const int n = matched_correctly + matched_wrongly;
    return n > 0 ? static_cast<double>(matched_correctly) / n : 0.0;
  }
  RecallCounts& operator+=(const RecallCounts& o);
};

/// True when the truth has what the evaluation needs: object ids and the true pose.
bool HasRecallTruth(const FrameTruth& truth);

/// The object id under a pixel (0 = nothing, or outside the image).
int ObjectAt(const FrameTruth& truth, const Eigen::Vector2f& pixel);

/// Where keypoint k of view a appears in view b (true poses and depth: the true depth of b, or its
/// measured depth when the truth has none), if it is visible there: in the image, on the same
/// object, not hidden behind a nearer surface. Needs HasRecallTruth of both truths.
std::optional<Eigen::Vector2f> TrueProjection(const FrameTruth& truth_a, const Keypoint& k,
                                              const Frame& frame_b, const FrameTruth& truth_b);

/// The object most of a cluster's keypoints lie on (ties: the smaller id).
int MajorityObject(const FrameTruth& truth, const FeatureSet& features,
                   const LandmarkCluster& cluster);

/// A landmark cluster of view a (weak clusters are not counted) is in the overlap when most of its
/// keypoints are visible in view b (project inside the image onto the same object, unoccluded); a
/// match is right when both clusters' majority object ids agree (the partner may be weak). All
/// counts are 0 unless both truths have HasRecallTruth.
RecallCounts EvaluateClusterRecall(const Frame& frame_a, const FrameTruth& truth_a,
                                   const FeatureSet& features_a,
                                   const std::vector<LandmarkCluster>& clusters_a,
                                   const Frame& frame_b, const FrameTruth& truth_b,
                                   const FeatureSet& features_b,
                                   const std::vector<LandmarkCluster>& clusters_b,
                                   const ClusterMatchResult& matches);

/// A keypoint of view a (with depth; of `subset_a`, indices, when it is not empty: the keypoints
/// that were matched) is in the overlap when it is visible in view b; a match is right when the
/// matched keypoint lies within `pixel_tolerance` of its true projection. All counts are 0 unless
/// both truths have HasRecallTruth.
RecallCounts EvaluateKeypointRecall(const Frame& frame_a, const FrameTruth& truth_a,
                                    const FeatureSet& features_a, const Frame& frame_b,
                                    const FrameTruth& truth_b, const FeatureSet& features_b,
                                    const std::vector<KeypointMatch>& matches,
                                    const std::vector<int>& subset_a = {},
                                    double pixel_tolerance = 4.0);

}  // namespace cairn::evaluation
