#pragma once
// Internal to the cluster matching (cluster_matching.cpp, guided_cluster_matching.cpp): which
// cluster a keypoint belongs to, and the seed's association rule on keypoint-match votes.
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "cairn/frontend/cluster_matching.h"

namespace cairn::internal {

/// The clustered keypoints of a view: each keypoint belongs to the first cluster that names it.
struct ClusterMembership {
  std::map<int, int> cluster_of;  // keypoint index -> cluster index
  std::vector<int> keypoints;     // the clustered keypoints, in cluster order
};

/// Throws InputError when a cluster names a keypoint outside [0, keypoint_count).
ClusterMembership MembershipOf(const std::vector<LandmarkCluster>& clusters,
                               std::size_t keypoint_count);

/// Throws InputError when a feature set's keypoint and descriptor counts differ, or the two sets'
/// descriptor types differ.
void CheckCompatible(const FeatureSet& a, const FeatureSet& b);

/// Keypoint matches grouped by the pair (cluster of a, cluster of b) they link.
using ClusterVotes = std::map<std::pair<int, int>, std::vector<KeypointMatch>>;

/// Removes the votes between two weak clusters (LandmarkCluster::weak): no landmark on either side.
void DropWeakPairs(const std::vector<LandmarkCluster>& clusters_a,
                   const std::vector<LandmarkCluster>& clusters_b, ClusterVotes* votes);

/// Seed 000 Sect. 3.3: a cluster of a is associated with the cluster of b that most of its votes
/// name, when they are at least min_votes and (mutual) that cluster's best partner is a as well.
/// Sets result->clusters (in order of the clusters of a) and result->dropped_disagreeing (the
/// votes that support no association, out of result->candidate_matches). `shared_b`: clusters of b
/// that another association already holds; a cluster of a may be associated with one of them
/// without being its best partner.
void AssociateByVotes(const ClusterVotes& votes, int min_votes, bool mutual,
                      ClusterMatchResult* result, const std::set<int>* shared_b = nullptr);

}  // namespace cairn::internal
