#include "cluster_votes.h"

#include <string>

#include "cairn/graph/error.h"

namespace cairn::internal {

ClusterMembership MembershipOf(const std::vector<LandmarkCluster>& clusters,
                               std::size_t keypoint_count) {
  ClusterMembership membership;
  for (std::size_t c = 0; c < clusters.size(); ++c)
    for (int k : clusters[c].keypoints) {
      if (k < 0 || static_cast<std::size_t>(k) >= keypoint_count)
        throw InputError("matching: cluster " + std::to_string(c) + " names keypoint " +
                         std::to_string(k) + ", the view has " + std::to_string(keypoint_count));
      if (membership.cluster_of.emplace(k, static_cast<int>(c)).second)
        membership.keypoints.push_back(k);
    }
  return membership;
}

void CheckCompatible(const FeatureSet& a, const FeatureSet& b) {
  if (static_cast<int>(a.size()) != a.descriptors.rows ||
      static_cast<int>(b.size()) != b.descriptors.rows)
    throw InputError("matching: a feature set has a different number of keypoints and descriptors");
  if (!a.empty() && !b.empty() &&
      (a.descriptors.type() != b.descriptors.type() || a.descriptors.cols != b.descriptors.cols))
    throw InputError(std::string("matching: descriptor types differ (") + ToString(a.kind) +
                     " vs " + ToString(b.kind) + ")");
}

void DropWeakPairs(const std::vector<LandmarkCluster>& clusters_a,
                   const std::vector<LandmarkCluster>& clusters_b, ClusterVotes* votes) {
  for (auto it = votes->begin(); it != votes->end();)
    if (clusters_a[static_cast<std::size_t>(it->first.first)].weak &&
        clusters_b[static_cast<std::size_t>(it->first.second)].weak)
      it = votes->erase(it);
    else
      ++it;
}

void AssociateByVotes(const ClusterVotes& votes, int min_votes, bool mutual,
                      ClusterMatchResult* result, const std::set<int>* shared_b) {
  std::map<int, std::pair<int, int>> best_for_a, best_for_b;  // cluster -> (partner, votes)
  for (const auto& [key, list] : votes) {
    const int n = static_cast<int>(list.size());
    auto& ba = best_for_a[key.first];
    if (n > ba.second) ba = {key.second, n};
    auto& bb = best_for_b[key.second];
    if (n > bb.second) bb = {key.first, n};
  }
  result->clusters.clear();
  int supporting = 0;
  for (const auto& [ca, best] : best_for_a) {
    const auto& [cb, n] = best;
    if (n < min_votes) continue;
    const bool shared = shared_b != nullptr && shared_b->count(cb) != 0;
    if (mutual && !shared && best_for_b.at(cb).first != ca) continue;
    result->clusters.push_back({ca, cb, votes.at({ca, cb})});
    supporting += n;
  }
  result->dropped_disagreeing = result->candidate_matches - supporting;
}

}  // namespace cairn::internal
