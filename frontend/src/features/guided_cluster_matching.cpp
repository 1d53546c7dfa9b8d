// Guided cluster matching: the second pass of the cluster matching, with the registration's motion
// (cluster_matching.h, GuidedClusterMatchOptions).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nanoflann.hpp>
#include <opencv2/core.hpp>

#include "cairn/frontend/cluster_matching.h"
#include "cairn/graph/error.h"
#include "cluster_votes.h"

namespace cairn {

namespace {

// The clustered keypoints of view b with depth, by their projection into b (a kd-tree, nanoflann).
class ProjectedKeypoints {
 public:
  ProjectedKeypoints(const FeatureSet& features, const std::vector<int>& clustered,
                     const PinholeCamera& camera)
      : cloud_{&pixels_} {
    for (int k : clustered) {
      const Keypoint& keypoint = features.keypoints[static_cast<std::size_t>(k)];
      if (!keypoint.has_depth || keypoint.point_camera.z() <= 0.0) continue;
      keypoints_.push_back(k);
      pixels_.push_back(camera.Project(keypoint.point_camera).cast<float>());
      depths_.push_back(keypoint.point_camera.z());
    }
    if (!pixels_.empty())  // nanoflann refuses to build over no points
      tree_ = std::make_unique<Tree>(2, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }

  // Keypoints (indices into the view's features) whose projection lies within radius_px of `pixel`
  // and whose depth lies within depth_tolerance_m of `depth`.
  std::vector<int> Near(const Eigen::Vector2f& pixel, float radius_px, double depth,
                        double depth_tolerance_m) const {
    std::vector<int> near;
    if (!tree_) return near;
    std::vector<std::pair<std::uint32_t, float>> found;
    const float query[2] = {pixel.x(), pixel.y()};
    tree_->radiusSearch(query, radius_px * radius_px, found,
                        nanoflann::SearchParams(32, 0.0F, false));
    for (const auto& [i, squared_distance] : found)
      if (std::abs(depths_[i] - depth) <= depth_tolerance_m) near.push_back(keypoints_[i]);
    return near;
  }

 private:
  struct Cloud {  // nanoflann's dataset interface
    const std::vector<Eigen::Vector2f>* pixels;
    std::size_t kdtree_get_point_count() const { return pixels->size(); }
    float kdtree_get_pt(std::size_t i, std::size_t dim) const {
      return (*pixels)[i][static_cast<Eigen::Index>(dim)];
    }
    template <class BoundingBox>
    bool kdtree_get_bbox(BoundingBox& /*box*/) const {
      return false;  // let nanoflann compute it
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>,
                                                   Cloud, 2, std::uint32_t>;

  std::vector<int> keypoints_;
  std::vector<Eigen::Vector2f> pixels_;
  std::vector<double> depths_;
  Cloud cloud_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace

ClusterMatchResult MatchClustersWithMotion(const FeatureSet& features_a,
                                           const std::vector<LandmarkCluster>& clusters_a,
                                           const FeatureSet& features_b,
                                           const std::vector<LandmarkCluster>& clusters_b,
                                           const Pose3& T_b_a, const PinholeCamera& camera_b,
                                           const ClusterMatchResult& appearance,
                                           const GuidedClusterMatchOptions& options) {
  internal::CheckCompatible(features_a, features_b);
  const internal::ClusterMembership membership_a =
      internal::MembershipOf(clusters_a, features_a.size());
  const internal::ClusterMembership membership_b =
      internal::MembershipOf(clusters_b, features_b.size());
  ClusterMatchResult result;
  if (membership_a.keypoints.empty() || membership_b.keypoints.empty()) return result;
  const ProjectedKeypoints projected_b(features_b, membership_b.keypoints, camera_b);
  const int norm = features_a.BinaryDescriptors() ? cv::NORM_HAMMING : cv::NORM_L2;
  auto descriptor_distance = [&](int a, int b) {
    return static_cast<float>(
        cv::norm(features_a.descriptors.row(a), features_b.descriptors.row(b), norm));
  };
  // The clustered keypoints of b within radius_px of where keypoint a must appear (and at its
  // depth).
  auto near_prediction = [&](int a, float radius_px) -> std::vector<int> {
    const Keypoint& keypoint = features_a.keypoints[static_cast<std::size_t>(a)];
    if (!keypoint.has_depth) return {};
    const Eigen::Vector3d p_b = T_b_a * keypoint.point_camera;
    if (p_b.z() <= 0.0) return {};
    const double tolerance =
        options.depth_tolerance_m + options.depth_tolerance_per_m2 * p_b.z() * p_b.z();
    return projected_b.Near(camera_b.Project(p_b).cast<float>(), radius_px, p_b.z(), tolerance);
  };
  auto candidates = [&](int a) { return near_prediction(a, options.window_px); };
  // The appearance result must describe these clusters.
  for (const ClusterMatch& association : appearance.clusters) {
    if (association.cluster_a < 0 || association.cluster_a >= static_cast<int>(clusters_a.size()) ||
        association.cluster_b < 0 || association.cluster_b >= static_cast<int>(clusters_b.size()))
      throw InputError("guided matching: the appearance association " +
                       std::to_string(association.cluster_a) + " -> " +
                       std::to_string(association.cluster_b) + " names a cluster out of range");
    for (const KeypointMatch& m : association.matches)
      if (m.a < 0 || m.a >= static_cast<int>(features_a.size()) || m.b < 0 ||
          m.b >= static_cast<int>(features_b.size()))
        throw InputError("guided matching: an appearance match names keypoint " +
                         std::to_string(m.a) + " -> " + std::to_string(m.b) + ", out of range");
  }

  // The descriptor distance of a right match in these two views: the appearance pass's median.
  float max_distance = std::numeric_limits<float>::infinity();
  const std::vector<KeypointMatch> appearance_matches = appearance.AllMatches();
  if (options.max_distance_factor > 0.0F && appearance_matches.size() >= 5) {
    std::vector<float> distances;
    for (const KeypointMatch& m : appearance_matches) distances.push_back(m.distance);
    std::nth_element(distances.begin(), distances.begin() + static_cast<long>(distances.size() / 2),
                     distances.end());
    max_distance = options.max_distance_factor * distances[distances.size() / 2];
  }

  // The appearance pass's associations that the motion confirms (at least min_keypoint_matches of
  // their matches land where the motion puts them) stand, with those matches as their support.
  auto agrees = [&](const KeypointMatch& m) {
    const std::vector<int> near = candidates(m.a);
    return std::find(near.begin(), near.end(), m.b) != near.end();
  };
  // An association whose matches the motion does not confirm (a repeated texture, a checkerboard,
  // matches a square off on the right object) still stands when the motion moves the cluster of a
  // onto the cluster of b: at least min_keypoint_matches of its keypoints land within
  // overlap_window_px of one of that cluster's keypoints.
  auto overlaps = [&](int cluster_a, int cluster_b) {
    int landing = 0;
    for (int a : clusters_a[static_cast<std::size_t>(cluster_a)].keypoints) {
      for (int b : near_prediction(a, options.overlap_window_px))
        if (membership_b.cluster_of.at(b) == cluster_b) {
          ++landing;
          break;
        }
      if (landing >= options.min_keypoint_matches) return true;
    }
    return false;
  };
  std::set<int> associated_a, associated_b, supporting_b;
  for (const ClusterMatch& association : appearance.clusters) {
    ClusterMatch confirmed{association.cluster_a, association.cluster_b, {}};
    for (const KeypointMatch& m : association.matches)
      if (agrees(m)) confirmed.matches.push_back(m);
    if (static_cast<int>(confirmed.matches.size()) < options.min_keypoint_matches) {
      if (!overlaps(association.cluster_a, association.cluster_b)) continue;
      confirmed.matches = association.matches;
    }
    associated_a.insert(confirmed.cluster_a);
    associated_b.insert(confirmed.cluster_b);
    for (const KeypointMatch& m : confirmed.matches) supporting_b.insert(m.b);
    result.clusters.push_back(std::move(confirmed));
  }
  // Keypoints of b the left-over clusters of a may match: those of the free clusters of b, or
  // (share_clusters_of_b) every one that supports no association yet.
  auto open_b = [&](int b) {
    return options.share_clusters_of_b ? supporting_b.count(b) == 0
                                       : associated_b.count(membership_b.cluster_of.at(b)) == 0;
  };

  // The other clusters: each keypoint of a sought among the keypoints of b's other clusters near
  // where it must appear; the best candidate by descriptor, when it passes the ratio test among
  // the candidates and the distance limit. Each keypoint of b is used once (the closer match
  // keeps it).
  std::map<int, KeypointMatch> by_b;
  for (int a : membership_a.keypoints) {
    if (associated_a.count(membership_a.cluster_of.at(a)) != 0) continue;
    float best = std::numeric_limits<float>::infinity(), second = best;
    int best_b = -1;
    for (int b : candidates(a)) {
      if (!open_b(b)) continue;
      const float d = descriptor_distance(a, b);
      if (d < best) {
        second = best, best = d, best_b = b;
      } else if (d < second) {
        second = d;
      }
    }
    // (A lone candidate: second = inf; ratio 1: the nearest unless tied.)
    if (best_b < 0 || best > max_distance ||
        (options.ratio < 1.0F && best >= options.ratio * second))
      continue;
    const KeypointMatch m{a, best_b, best};
    const auto [at, added] = by_b.emplace(best_b, m);
    if (!added && m.distance < at->second.distance) at->second = m;
  }
  // Matches of the appearance pass between those clusters that agree with the motion, for
  // keypoints still unmatched.
  std::set<int> matched_a;
  for (const auto& [b, m] : by_b) matched_a.insert(m.a);
  for (const KeypointMatch& m : appearance_matches) {
    if (matched_a.count(m.a) != 0 || by_b.count(m.b) != 0) continue;
    const auto ca = membership_a.cluster_of.find(m.a);
    const auto cb = membership_b.cluster_of.find(m.b);
    if (ca == membership_a.cluster_of.end() || cb == membership_b.cluster_of.end()) continue;
    if (associated_a.count(ca->second) != 0 || !open_b(m.b) || !agrees(m)) continue;
    by_b.emplace(m.b, m);
    matched_a.insert(m.a);
  }

  internal::ClusterVotes votes;
  for (const auto& [b, m] : by_b)
    votes[{membership_a.cluster_of.at(m.a), membership_b.cluster_of.at(m.b)}].push_back(m);
  internal::DropWeakPairs(clusters_a, clusters_b, &votes);
  ClusterMatchResult guided;
  guided.candidate_matches = static_cast<int>(by_b.size());
  internal::AssociateByVotes(votes, options.min_keypoint_matches, options.mutual_clusters, &guided,
                             options.share_clusters_of_b ? &associated_b : nullptr);
  // Both lists in order of the clusters of a.
  result.clusters.insert(result.clusters.end(), guided.clusters.begin(), guided.clusters.end());
  std::sort(result.clusters.begin(), result.clusters.end(),
            [](const ClusterMatch& x, const ClusterMatch& y) { return x.cluster_a < y.cluster_a; });
  int supporting = 0;
  for (const ClusterMatch& association : result.clusters)
    supporting += static_cast<int>(association.matches.size());
  result.candidate_matches = supporting + guided.dropped_disagreeing;
  result.dropped_disagreeing = guided.dropped_disagreeing;
  return result;
}

}  // namespace cairn
