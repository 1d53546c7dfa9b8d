#include "cairn/evaluation/landmark_recall.h"

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cairn/graph/error.h"

namespace cairn::evaluation {

RecallCounts& RecallCounts::operator+=(const RecallCounts& o) {
  in_overlap += o.in_overlap;
  matched_correctly += o.matched_correctly;
  matched_wrongly += o.matched_wrongly;
  return *this;
}

bool HasRecallTruth(const FrameTruth& truth) {
  return !truth.object_ids.empty() && truth.T_world_camera.has_value();
}

int ObjectAt(const FrameTruth& f, const Eigen::Vector2f& pixel) {
  const int u = static_cast<int>(std::lround(pixel.x()));
  const int v = static_cast<int>(std::lround(pixel.y()));
  if (u < 0 || v < 0 || u >= f.object_ids.cols || v >= f.object_ids.rows) return 0;
  return f.object_ids.at<int>(v, u);
}

// Where keypoint k of view a appears in view b, if it is visible there (same object, not hidden
// behind a nearer surface).
std::optional<Eigen::Vector2f> TrueProjection(const FrameTruth& a, const Keypoint& k,
                                              const Frame& frame_b, const FrameTruth& b) {
  if (!k.has_depth) return std::nullopt;
  const Pose3 T_b_a = b.T_world_camera->inverse() * *a.T_world_camera;
  const Eigen::Vector3d p_b = T_b_a * k.point_camera;
  if (p_b.z() <= 0.05) return std::nullopt;
  const Eigen::Vector2d uv = frame_b.camera.Project(p_b);
  const int u = static_cast<int>(std::lround(uv.x()));
  const int v = static_cast<int>(std::lround(uv.y()));
  if (u < 0 || v < 0 || u >= b.object_ids.cols || v >= b.object_ids.rows) return std::nullopt;
  if (b.object_ids.at<int>(v, u) != ObjectAt(a, k.pixel)) return std::nullopt;
  const cv::Mat& depth_b = b.depth.empty() ? frame_b.depth : b.depth;
  const float z = depth_b.at<float>(v, u);
  if (std::isfinite(z) && z > 0 && std::abs(z - p_b.z()) > 0.03 + 0.01 * p_b.z())
    return std::nullopt;
  return uv.cast<float>();
}

int MajorityObject(const FrameTruth& f, const FeatureSet& features, const LandmarkCluster& c) {
  std::map<int, int> votes;
  for (int k : c.keypoints) ++votes[ObjectAt(f, features.keypoints[k].pixel)];
  int best = 0, best_votes = -1;
  for (const auto& [id, n] : votes)
    if (n > best_votes) best = id, best_votes = n;
  return best;
}

RecallCounts EvaluateClusterRecall(const Frame& /*frame_a*/, const FrameTruth& truth_a,
                                   const FeatureSet& features_a,
                                   const std::vector<LandmarkCluster>& clusters_a,
                                   const Frame& frame_b, const FrameTruth& truth_b,
                                   const FeatureSet& features_b,
                                   const std::vector<LandmarkCluster>& clusters_b,
                                   const ClusterMatchResult& matches) {
  RecallCounts counts;
  if (!HasRecallTruth(truth_a) || !HasRecallTruth(truth_b)) return counts;
  std::map<int, int> partner;  // cluster a -> cluster b
  for (const ClusterMatch& m : matches.clusters) partner[m.cluster_a] = m.cluster_b;
  for (std::size_t c = 0; c < clusters_a.size(); ++c) {
    const LandmarkCluster& cluster = clusters_a[c];
    if (cluster.weak) continue;  // no landmark (its associations are with landmarks of b)
    const int object = MajorityObject(truth_a, features_a, cluster);
    int visible = 0;
    for (int k : cluster.keypoints)
      visible += TrueProjection(truth_a, features_a.keypoints[k], frame_b, truth_b) ? 1 : 0;
    const bool in_overlap = object != 0 && 2 * visible > static_cast<int>(cluster.keypoints.size());
    const auto it = partner.find(static_cast<int>(c));
    const bool right = it != partner.end() &&
                       MajorityObject(truth_b, features_b, clusters_b[it->second]) == object;
    if (in_overlap) {
      ++counts.in_overlap;
      if (right) ++counts.matched_correctly;
    }
    if (it != partner.end() && !right) ++counts.matched_wrongly;
  }
  return counts;
}

RecallCounts EvaluateKeypointRecall(const Frame& /*frame_a*/, const FrameTruth& truth_a,
                                    const FeatureSet& features_a, const Frame& frame_b,
                                    const FrameTruth& truth_b, const FeatureSet& features_b,
                                    const std::vector<KeypointMatch>& matches,
                                    const std::vector<int>& subset_a, double pixel_tolerance) {
  std::vector<bool> counted(features_a.size(), subset_a.empty());
  for (int i : subset_a) {
    if (i < 0 || static_cast<std::size_t>(i) >= features_a.size())
      throw InputError("keypoint recall: subset index " + std::to_string(i) + " outside the " +
                       std::to_string(features_a.size()) + " keypoints");
    counted[static_cast<std::size_t>(i)] = true;
  }
  RecallCounts counts;
  if (!HasRecallTruth(truth_a) || !HasRecallTruth(truth_b)) return counts;
  std::map<int, int> partner;
  for (const KeypointMatch& m : matches) partner[m.a] = m.b;
  for (std::size_t i = 0; i < features_a.size(); ++i) {
    if (!counted[i]) continue;
    const std::optional<Eigen::Vector2f> uv =
        TrueProjection(truth_a, features_a.keypoints[i], frame_b, truth_b);
    const auto it = partner.find(static_cast<int>(i));
    const bool right = it != partner.end() && uv &&
                       (features_b.keypoints[it->second].pixel - *uv).norm() <= pixel_tolerance;
    if (uv) {
      ++counts.in_overlap;
      if (right) ++counts.matched_correctly;
    }
    if (it != partner.end() && !right) ++counts.matched_wrongly;
  }
  return counts;
}

}  // namespace cairn::evaluation
