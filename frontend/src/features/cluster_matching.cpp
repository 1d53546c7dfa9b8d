#include "cairn/frontend/cluster_matching.h"

#include <map>
#include <string>

#include <opencv2/flann.hpp>
#include <opencv2/features2d.hpp>

#include "cairn/graph/error.h"

namespace cairn {

std::vector<KeypointMatch> ClusterMatchResult::AllMatches() const {
  std::vector<KeypointMatch> all;
  for (const ClusterMatch& c : clusters) all.insert(all.end(), c.matches.begin(), c.matches.end());
  return all;
}

namespace {

cv::Mat Rows(const cv::Mat& descriptors, const std::vector<int>& rows) {
  cv::Mat out(static_cast<int>(rows.size()), descriptors.cols, descriptors.type());
  for (std::size_t i = 0; i < rows.size(); ++i)
    descriptors.row(rows[i]).copyTo(out.row(static_cast<int>(i)));
  return out;
}

std::vector<int> AllIndices(const FeatureSet& f) {
  std::vector<int> all(f.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return all;
}

void CheckCompatible(const FeatureSet& a, const FeatureSet& b) {
  if (static_cast<int>(a.size()) != a.descriptors.rows || static_cast<int>(b.size()) != b.descriptors.rows)
    throw InputError("matching: a feature set has a different number of keypoints and descriptors");
  if (!a.empty() && !b.empty() &&
      (a.descriptors.type() != b.descriptors.type() || a.descriptors.cols != b.descriptors.cols))
    throw InputError(std::string("matching: descriptor types differ (") + DetectorName(a.kind) +
                     " vs " + DetectorName(b.kind) + ")");
}

}  // namespace

std::vector<KeypointMatch> MatchKeypoints(const FeatureSet& features_a, const std::vector<int>& subset_a_in,
                                          const FeatureSet& features_b, const std::vector<int>& subset_b_in,
                                          float ratio, int flann_checks) {
  CheckCompatible(features_a, features_b);
  const std::vector<int> subset_a = subset_a_in.empty() ? AllIndices(features_a) : subset_a_in;
  const std::vector<int> subset_b = subset_b_in.empty() ? AllIndices(features_b) : subset_b_in;
  std::vector<KeypointMatch> matches;
  if (subset_a.empty() || subset_b.size() < 2) return matches;

  const cv::Mat query = Rows(features_a.descriptors, subset_a);
  const cv::Mat train = Rows(features_b.descriptors, subset_b);
  cv::Ptr<cv::flann::IndexParams> index_params;
  if (features_a.BinaryDescriptors())
    index_params = cv::makePtr<cv::flann::LshIndexParams>(6, 12, 1);
  else
    index_params = cv::makePtr<cv::flann::KDTreeIndexParams>(4);
  cv::FlannBasedMatcher matcher(index_params, cv::makePtr<cv::flann::SearchParams>(flann_checks));
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(query, train, knn, 2);
  for (const auto& pair : knn) {
    if (pair.size() < 2) continue;  // LSH may return fewer neighbours
    if (pair[0].distance >= ratio * pair[1].distance) continue;
    matches.push_back({subset_a[pair[0].queryIdx], subset_b[pair[0].trainIdx], pair[0].distance});
  }
  return matches;
}

ClusterMatchResult MatchClusters(const FeatureSet& features_a,
                                 const std::vector<LandmarkCluster>& clusters_a,
                                 const FeatureSet& features_b,
                                 const std::vector<LandmarkCluster>& clusters_b,
                                 const ClusterMatchOptions& options) {
  CheckCompatible(features_a, features_b);
  // Which cluster each clustered keypoint belongs to.
  std::map<int, int> cluster_of_a, cluster_of_b;
  std::vector<int> subset_a, subset_b;
  for (std::size_t c = 0; c < clusters_a.size(); ++c)
    for (int k : clusters_a[c].keypoints)
      if (cluster_of_a.emplace(k, static_cast<int>(c)).second) subset_a.push_back(k);
  for (std::size_t c = 0; c < clusters_b.size(); ++c)
    for (int k : clusters_b[c].keypoints)
      if (cluster_of_b.emplace(k, static_cast<int>(c)).second) subset_b.push_back(k);

  ClusterMatchResult result;
  if (subset_a.empty() || subset_b.empty()) return result;  // (an empty subset would mean "all")
  const std::vector<KeypointMatch> candidates =
      MatchKeypoints(features_a, subset_a, features_b, subset_b, options.ratio, options.flann_checks);
  result.candidate_matches = static_cast<int>(candidates.size());

  // Votes: how many keypoint matches link cluster a to cluster b.
  std::map<std::pair<int, int>, std::vector<KeypointMatch>> votes;
  for (const KeypointMatch& m : candidates)
    votes[{cluster_of_a.at(m.a), cluster_of_b.at(m.b)}].push_back(m);
  std::map<int, std::pair<int, int>> best_for_a, best_for_b;  // cluster -> (partner, votes)
  for (const auto& [key, list] : votes) {
    const int n = static_cast<int>(list.size());
    auto& ba = best_for_a[key.first];
    if (n > ba.second) ba = {key.second, n};
    auto& bb = best_for_b[key.second];
    if (n > bb.second) bb = {key.first, n};
  }
  int supporting = 0;
  for (const auto& [ca, best] : best_for_a) {
    const auto& [cb, n] = best;
    if (n < options.min_keypoint_matches) continue;
    if (options.mutual_clusters && best_for_b.at(cb).first != ca) continue;
    ClusterMatch match;
    match.cluster_a = ca;
    match.cluster_b = cb;
    match.matches = votes.at({ca, cb});
    supporting += n;
    result.clusters.push_back(std::move(match));
  }
  result.dropped_disagreeing = result.candidate_matches - supporting;
  return result;
}

}  // namespace cairn
