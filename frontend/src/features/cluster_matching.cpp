#include "cairn/frontend/cluster_matching.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

#include "cairn/graph/error.h"
#include "cluster_votes.h"
#include "flann_seed.h"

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

// Ratio-test matches of the keypoints `a` against the keypoints `b` only (exhaustive: clusters
// hold tens of keypoints). Each keypoint of b is used once (the closer match keeps it).
std::vector<KeypointMatch> MatchWithinPair(const FeatureSet& features_a, const std::vector<int>& a,
                                           const FeatureSet& features_b, const std::vector<int>& b,
                                           float ratio) {
  std::vector<KeypointMatch> matches;
  if (a.empty() || b.size() < 2) return matches;
  cv::BFMatcher matcher(features_a.BinaryDescriptors() ? cv::NORM_HAMMING : cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(Rows(features_a.descriptors, a), Rows(features_b.descriptors, b), knn, 2);
  std::map<int, KeypointMatch> by_b;
  for (const auto& pair : knn) {
    if (pair.size() < 2 || pair[0].distance >= ratio * pair[1].distance) continue;
    const KeypointMatch m{a[static_cast<std::size_t>(pair[0].queryIdx)],
                          b[static_cast<std::size_t>(pair[0].trainIdx)], pair[0].distance};
    const auto [at, added] = by_b.emplace(m.b, m);
    if (!added && m.distance < at->second.distance) at->second = m;
  }
  for (const auto& [kb, m] : by_b) matches.push_back(m);
  return matches;
}

// The matches of one cluster pair that agree with a rigid motion: a rigid motion keeps the
// distance between any two 3D points, so a match is kept when its distances to at least
// min_keypoint_matches - 1 other matches agree in both views within rigid_check_threshold_m +
// rigid_check_relative * distance (depth noise grows with the distance). A match to a similar
// texture elsewhere disagrees with the right ones. All of them when the check is off.
std::vector<KeypointMatch> RigidlyConsistent(const FeatureSet& features_a,
                                             const FeatureSet& features_b,
                                             const std::vector<KeypointMatch>& matches,
                                             const ClusterMatchOptions& options) {
  if (options.rigid_check_threshold_m <= 0.0) return matches;
  const std::size_t n = matches.size();
  std::vector<Eigen::Vector3d> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = features_a.keypoints[static_cast<std::size_t>(matches[i].a)].point_camera;
    b[i] = features_b.keypoints[static_cast<std::size_t>(matches[i].b)].point_camera;
  }
  std::vector<int> agree(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double da = (a[i] - a[j]).norm(), db = (b[i] - b[j]).norm();
      if (std::abs(da - db) <=
          options.rigid_check_threshold_m + options.rigid_check_relative * std::max(da, db))
        ++agree[i], ++agree[j];
    }
  std::vector<KeypointMatch> kept;
  for (std::size_t i = 0; i < n; ++i)
    if (agree[i] + 1 >= options.min_keypoint_matches) kept.push_back(matches[i]);
  return kept;
}

}  // namespace

struct DescriptorIndex::Impl {
  std::vector<int> subset;  // row i of the index is keypoint subset[i]
  cv::Mat descriptors;      // the indexed rows
  bool binary = false;
  int type = -1, cols = 0;
  DetectorKind kind = DetectorKind::kSift;
  std::unique_ptr<cv::FlannBasedMatcher> matcher;  // trained on `descriptors`; empty when < 2 rows
};

DescriptorIndex::DescriptorIndex(const FeatureSet& features, std::vector<int> subset,
                                 int flann_checks)
    : impl_(std::make_unique<Impl>()) {
  if (static_cast<int>(features.size()) != features.descriptors.rows)
    throw InputError("matching: a feature set has a different number of keypoints and descriptors");
  for (int k : subset)
    if (k < 0 || k >= static_cast<int>(features.size()))
      throw InputError("matching: keypoint index " + std::to_string(k) + " out of range");
  impl_->subset = std::move(subset);
  impl_->binary = features.BinaryDescriptors();
  impl_->type = features.descriptors.type();
  impl_->cols = features.descriptors.cols;
  impl_->kind = features.kind;
  if (impl_->subset.size() < 2) return;  // the ratio test needs two neighbours
  impl_->descriptors = Rows(features.descriptors, impl_->subset);
  cv::Ptr<cv::flann::IndexParams> index_params;
  // LSH: 6 tables of 12-bit keys, without multi-probing (probing neighbouring buckets costs
  // several times the matching time for the same trajectory; docs/frontend_tuning_log.md).
  if (impl_->binary)
    index_params = cv::makePtr<cv::flann::LshIndexParams>(6, 12, 0);
  else
    index_params = cv::makePtr<cv::flann::KDTreeIndexParams>(4);
  impl_->matcher = std::make_unique<cv::FlannBasedMatcher>(
      index_params, cv::makePtr<cv::flann::SearchParams>(flann_checks));
  impl_->matcher->add(std::vector<cv::Mat>{impl_->descriptors});
  const internal::ScopedFlannSeed seed;  // the trees depend on the descriptors only
  impl_->matcher->train();
}
DescriptorIndex::DescriptorIndex(DescriptorIndex&&) noexcept = default;
DescriptorIndex& DescriptorIndex::operator=(DescriptorIndex&&) noexcept = default;
DescriptorIndex::~DescriptorIndex() = default;

std::size_t DescriptorIndex::size() const {
  return impl_ && impl_->matcher ? impl_->subset.size() : 0;
}

std::vector<KeypointMatch> DescriptorIndex::Match(const FeatureSet& features_a,
                                                  const std::vector<int>& subset_a,
                                                  float ratio) const {
  if (static_cast<int>(features_a.size()) != features_a.descriptors.rows)
    throw InputError("matching: a feature set has a different number of keypoints and descriptors");
  std::vector<KeypointMatch> matches;
  if (features_a.empty() || size() == 0) return matches;
  if (features_a.descriptors.type() != impl_->type || features_a.descriptors.cols != impl_->cols)
    throw InputError(std::string("matching: descriptor types differ (") +
                     ToString(features_a.kind) + " vs " + ToString(impl_->kind) + ")");
  if (subset_a.empty()) return matches;
  for (int k : subset_a)
    if (k < 0 || k >= static_cast<int>(features_a.size()))
      throw InputError("matching: keypoint index " + std::to_string(k) + " out of range");
  const cv::Mat query = Rows(features_a.descriptors, subset_a);
  std::vector<std::vector<cv::DMatch>> knn;
  impl_->matcher->knnMatch(query, knn, 2);
  for (const auto& pair : knn) {
    if (pair.size() < 2) continue;  // LSH may return fewer neighbours
    if (pair[0].distance >= ratio * pair[1].distance) continue;
    matches.push_back({subset_a[static_cast<std::size_t>(pair[0].queryIdx)],
                       impl_->subset[static_cast<std::size_t>(pair[0].trainIdx)],
                       pair[0].distance});
  }
  return matches;
}

std::vector<KeypointMatch> MatchKeypoints(const FeatureSet& features_a,
                                          const std::vector<int>& subset_a,
                                          const FeatureSet& features_b,
                                          const std::vector<int>& subset_b, float ratio,
                                          int flann_checks) {
  internal::CheckCompatible(features_a, features_b);
  return DescriptorIndex(features_b, subset_b.empty() ? AllIndices(features_b) : subset_b,
                         flann_checks)
      .Match(features_a, subset_a.empty() ? AllIndices(features_a) : subset_a, ratio);
}

ClusterMatchResult MatchClusters(const FeatureSet& features_a,
                                 const std::vector<LandmarkCluster>& clusters_a,
                                 const FeatureSet& features_b,
                                 const std::vector<LandmarkCluster>& clusters_b,
                                 const ClusterMatchOptions& options) {
  internal::CheckCompatible(features_a, features_b);
  const internal::ClusterMembership membership_a =
      internal::MembershipOf(clusters_a, features_a.size());
  const internal::ClusterMembership membership_b =
      internal::MembershipOf(clusters_b, features_b.size());
  const std::map<int, int>& cluster_of_a = membership_a.cluster_of;
  const std::map<int, int>& cluster_of_b = membership_b.cluster_of;
  const std::vector<int>& subset_a = membership_a.keypoints;
  const std::vector<int>& subset_b = membership_b.keypoints;

  ClusterMatchResult result;
  if (subset_a.empty() || subset_b.empty()) return result;  // (an empty subset would mean "all")
  // Votes: how many keypoint matches link cluster a to cluster b.
  internal::ClusterVotes votes;
  if (options.ratio_within_cluster_pairs) {
    // Nearest neighbours (a ratio of 1 drops exact ties only) propose the pairs.
    std::map<std::pair<int, int>, int> proposals;
    for (const KeypointMatch& m :
         MatchKeypoints(features_a, subset_a, features_b, subset_b, 1.0F, options.flann_checks))
      ++proposals[{cluster_of_a.at(m.a), cluster_of_b.at(m.b)}];
    for (const auto& [pair, n] : proposals) {
      if (n < options.candidate_min_votes) continue;
      if (clusters_a[pair.first].weak && clusters_b[pair.second].weak)
        continue;  // no landmark on either side
      std::vector<KeypointMatch> within =
          MatchWithinPair(features_a, clusters_a[pair.first].keypoints, features_b,
                          clusters_b[pair.second].keypoints, options.ratio);
      result.candidate_matches += static_cast<int>(within.size());
      within = RigidlyConsistent(features_a, features_b, within, options);
      if (!within.empty()) votes[pair] = std::move(within);
    }
  } else {
    const std::vector<KeypointMatch> candidates = MatchKeypoints(
        features_a, subset_a, features_b, subset_b, options.ratio, options.flann_checks);
    result.candidate_matches = static_cast<int>(candidates.size());
    for (const KeypointMatch& m : candidates)
      votes[{cluster_of_a.at(m.a), cluster_of_b.at(m.b)}].push_back(m);
  }
  internal::DropWeakPairs(clusters_a, clusters_b, &votes);
  internal::AssociateByVotes(votes, options.min_keypoint_matches, options.mutual_clusters, &result);
  return result;
}

}  // namespace cairn
