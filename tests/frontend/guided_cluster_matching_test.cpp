// The guided second pass of the cluster matching (MatchClustersWithMotion): with the views'
// motion it associates clusters by keypoints that appear where the motion puts them, and drops
// associations that disagree with it.

#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/evaluation/landmark_recall.h"
#include "cairn/frontend/cluster_matching.h"
#include "cairn/frontend/features.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

const synthetic::Scene& DefaultScene() {
  static const synthetic::Scene scene = synthetic::GenerateRubbleScene(synthetic::SceneOptions{});
  return scene;
}

synthetic::SimulatedFrame LoopFrame(std::size_t index) {
  synthetic::TrajectoryOptions to;
  to.frames = 300;
  static const Trajectory trajectory = synthetic::LoopTrajectory(DefaultScene().room_size, to);
  synthetic::SensorConfig sensor;
  sensor.model = synthetic::SensorModel::kKinect;
  return synthetic::SimulateFrame(DefaultScene(), PinholeCamera{}, trajectory[index].T_world_body,
                                  trajectory[index].timestamp, sensor, 3);
}

// Clusters: the keypoints with depth in a 3x3 grid of image cells. `labels` permutes them (cell c
// is cluster labels[c]), so that the association must be found, not assumed.
std::vector<LandmarkCluster> GridClusters(const FeatureSet& f, const PinholeCamera& camera,
                                          const std::vector<int>& labels) {
  std::vector<LandmarkCluster> clusters(9);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!f.keypoints[i].has_depth) continue;
    const int cx = std::min(2, static_cast<int>(3 * f.keypoints[i].pixel.x() / camera.width));
    const int cy = std::min(2, static_cast<int>(3 * f.keypoints[i].pixel.y() / camera.height));
    clusters[static_cast<std::size_t>(labels[static_cast<std::size_t>(3 * cy + cx)])]
        .keypoints.push_back(static_cast<int>(i));
  }
  for (std::size_t c = 0; c < clusters.size(); ++c) clusters[c].id = static_cast<int>(c);
  return clusters;
}

struct TwoViews {
  Frame a, b;
  FrameTruth truth_a, truth_b;
  FeatureSet fa, fb;
  Pose3 T_b_a;
};

TwoViews LoopViews(std::size_t ia, std::size_t ib) {
  synthetic::SimulatedFrame a = LoopFrame(ia), b = LoopFrame(ib);
  TwoViews v{
      std::move(a.frame), std::move(b.frame), std::move(a.truth), std::move(b.truth), {}, {}, {}};
  const FeatureDetector detector;
  v.fa = detector.Detect(IntensityImage(v.a), cv::Mat(), v.a.depth, cv::Mat(), v.a.camera);
  v.fb = detector.Detect(IntensityImage(v.b), cv::Mat(), v.b.depth, cv::Mat(), v.b.camera);
  v.T_b_a = v.truth_b.T_world_camera->inverse() * *v.truth_a.T_world_camera;
  return v;
}

// The true cell of b where keypoint a appears (-1: outside the image).
int TrueCell(const TwoViews& v, int a) {
  const Eigen::Vector3d p_b = v.T_b_a * v.fa.keypoints[static_cast<std::size_t>(a)].point_camera;
  const Eigen::Vector2d uv = v.b.camera.Project(p_b);
  if (p_b.z() <= 0 || uv.x() < 0 || uv.y() < 0 || uv.x() >= v.b.camera.width ||
      uv.y() >= v.b.camera.height)
    return -1;
  return 3 * std::min(2, static_cast<int>(3 * uv.y() / v.b.camera.height)) +
         std::min(2, static_cast<int>(3 * uv.x() / v.b.camera.width));
}

TEST(GuidedClusterMatching, EveryMatchLiesWhereTheMotionPutsItAndNoneIsLost) {
  // Two views of the loop 6 frames apart (about 30 cm): the cells of a move into other cells of b.
  const TwoViews v = LoopViews(40, 46);
  const std::vector<int> identity = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  const std::vector<int> shuffled = {4, 7, 1, 8, 0, 3, 6, 2, 5};
  const auto ca = GridClusters(v.fa, v.a.camera, identity);
  const auto cb = GridClusters(v.fb, v.b.camera, shuffled);
  const ClusterMatchResult appearance = MatchClusters(v.fa, ca, v.fb, cb);
  const ClusterMatchResult guided =
      MatchClustersWithMotion(v.fa, ca, v.fb, cb, v.T_b_a, v.b.camera, appearance);
  ASSERT_FALSE(guided.clusters.empty());
  // Within a small window more keypoints pass than against the whole view (here 208 vs 155).
  EXPECT_GT(guided.AllMatches().size(), appearance.AllMatches().size());
  const GuidedClusterMatchOptions options;
  for (const ClusterMatch& m : guided.clusters) {
    EXPECT_GE(m.matches.size(), 3u);
    for (const KeypointMatch& k : m.matches) {
      // Within the window and the depth tolerance of the true projection (the motion is the truth).
      const Eigen::Vector3d p_b =
          v.T_b_a * v.fa.keypoints[static_cast<std::size_t>(k.a)].point_camera;
      const Eigen::Vector3d q_b = v.fb.keypoints[static_cast<std::size_t>(k.b)].point_camera;
      EXPECT_LE((v.b.camera.Project(p_b) - v.b.camera.Project(q_b)).norm(),
                options.window_px + 1e-3);
      EXPECT_LE(
          std::abs(p_b.z() - q_b.z()),
          options.depth_tolerance_m + options.depth_tolerance_per_m2 * p_b.z() * p_b.z() + 1e-9);
    }
  }
  // Most votes of a guided association come from keypoints whose true projection lies in the
  // associated cell of b (a cell's keypoints spread over up to four cells of b, so the association
  // follows the majority).
  int agreeing = 0, total = 0;
  for (const ClusterMatch& m : guided.clusters)
    for (const KeypointMatch& k : m.matches) {
      ++total;
      agreeing += shuffled[static_cast<std::size_t>(TrueCell(v, k.a))] == m.cluster_b ? 1 : 0;
    }
  EXPECT_GE(agreeing, 0.9 * total);
  // Every appearance association that the motion confirms survives the guided pass.
  for (const ClusterMatch& m : appearance.clusters) {
    int consistent = 0;
    for (const KeypointMatch& k : m.matches) {
      const Eigen::Vector3d p_b =
          v.T_b_a * v.fa.keypoints[static_cast<std::size_t>(k.a)].point_camera;
      consistent += (v.b.camera.Project(p_b) -
                     v.b.camera.Project(v.fb.keypoints[static_cast<std::size_t>(k.b)].point_camera))
                                .norm() <= 2.0
                        ? 1
                        : 0;
    }
    if (consistent < 10) continue;
    bool kept = false;
    for (const ClusterMatch& g : guided.clusters)
      kept |= g.cluster_a == m.cluster_a && g.cluster_b == m.cluster_b;
    EXPECT_TRUE(kept) << "cluster " << m.cluster_a << " lost its confirmed partner " << m.cluster_b;
  }
}

TEST(GuidedClusterMatching, AnAssociationThatDisagreesWithTheMotionIsDropped) {
  const TwoViews v = LoopViews(40, 43);
  const std::vector<int> identity = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  const auto ca = GridClusters(v.fa, v.a.camera, identity);
  const auto cb = GridClusters(v.fb, v.b.camera, identity);
  // A wrong association the appearance pass might make (a repeated texture): the keypoints of a's
  // top-left cell matched to those of b's bottom-right cell.
  ClusterMatchResult wrong;
  ClusterMatch bad{0, 8, {}};
  for (std::size_t i = 0; i < 6 && i < ca[0].keypoints.size() && i < cb[8].keypoints.size(); ++i)
    bad.matches.push_back({ca[0].keypoints[i], cb[8].keypoints[i], 1.0F});
  ASSERT_EQ(bad.matches.size(), 6u);
  wrong.clusters.push_back(bad);
  // A right association whose keypoint matches are all wrong (a checkerboard matched a square off):
  // the centre cell with itself (3 frames move it by a fraction of its size), the keypoints
  // paired in reverse order.
  ClusterMatch off_by_a_square{4, 4, {}};
  for (std::size_t i = 0; i < 6 && i < ca[4].keypoints.size() && i < cb[4].keypoints.size(); ++i)
    off_by_a_square.matches.push_back(
        {ca[4].keypoints[i], cb[4].keypoints[cb[4].keypoints.size() - 1 - i], 1.0F});
  wrong.clusters.push_back(off_by_a_square);
  const ClusterMatchResult guided =
      MatchClustersWithMotion(v.fa, ca, v.fb, cb, v.T_b_a, v.b.camera, wrong);
  bool centre_kept = false;
  for (const ClusterMatch& m : guided.clusters) {
    EXPECT_FALSE(m.cluster_a == 0 && m.cluster_b == 8);
    // Kept as it was (its own matches), not found again by the guided search.
    centre_kept |= m.cluster_a == 4 && m.cluster_b == 4 &&
                   m.matches.size() == off_by_a_square.matches.size() &&
                   m.matches.front().b == off_by_a_square.matches.front().b;
  }
  EXPECT_TRUE(centre_kept) << "the motion moves the centre cell onto itself";
  // With a motion 1.5 m off sideways (every keypoint moves by more than a cell's width), nothing
  // lands where its partner is, nor on its partner's cell: no association at all.
  const Pose3 off = Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.5, 0, 0)) * v.T_b_a;
  const ClusterMatchResult lost = MatchClustersWithMotion(v.fa, ca, v.fb, cb, off, v.b.camera,
                                                          MatchClusters(v.fa, ca, v.fb, cb));
  EXPECT_TRUE(lost.clusters.empty());
}

TEST(GuidedClusterMatching, TwoClustersOfOneObjectMayShareItsClusterInTheOtherView) {
  // The centre cell of a cut in two clusters (one object whose faces a crease or a neck cut
  // apart), whole in b: with share_clusters_of_b both halves are associated with it.
  const TwoViews v = LoopViews(40, 41);
  const std::vector<int> identity = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  std::vector<LandmarkCluster> ca = GridClusters(v.fa, v.a.camera, identity);
  const std::vector<LandmarkCluster> cb = GridClusters(v.fb, v.b.camera, identity);
  LandmarkCluster right_half;
  right_half.id = 9;
  std::vector<int> left_half;
  for (int k : ca[4].keypoints)
    (v.fa.keypoints[static_cast<std::size_t>(k)].pixel.x() < 0.5F * v.a.camera.width
         ? left_half
         : right_half.keypoints)
        .push_back(k);
  ca[4].keypoints = left_half;
  ca.push_back(right_half);
  ASSERT_GE(left_half.size(), 20u);
  ASSERT_GE(right_half.keypoints.size(), 20u);
  const ClusterMatchResult appearance = MatchClusters(v.fa, ca, v.fb, cb);
  auto partners_of_centre = [](const ClusterMatchResult& r) {
    std::set<int> a;
    for (const ClusterMatch& m : r.clusters)
      if (m.cluster_b == 4) a.insert(m.cluster_a);
    return a;
  };
  EXPECT_EQ(partners_of_centre(appearance).size(), 1u) << "the appearance pass is one to one";
  const ClusterMatchResult shared =
      MatchClustersWithMotion(v.fa, ca, v.fb, cb, v.T_b_a, v.b.camera, appearance);
  EXPECT_EQ(partners_of_centre(shared), (std::set<int>{4, 9}));
  // A keypoint of b supports one association only.
  std::set<int> used_b;
  for (const ClusterMatch& m : shared.clusters)
    for (const KeypointMatch& k : m.matches)
      EXPECT_TRUE(used_b.insert(k.b).second) << "keypoint " << k.b;
  GuidedClusterMatchOptions one_to_one;
  one_to_one.share_clusters_of_b = false;
  const ClusterMatchResult single =
      MatchClustersWithMotion(v.fa, ca, v.fb, cb, v.T_b_a, v.b.camera, appearance, one_to_one);
  EXPECT_EQ(partners_of_centre(single).size(), 1u);
}

TEST(GuidedClusterMatching, WeakClustersArePartnersOfLandmarksNeverOfEachOther) {
  const TwoViews v = LoopViews(40, 41);
  const std::vector<int> identity = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  std::vector<LandmarkCluster> ca = GridClusters(v.fa, v.a.camera, identity);
  std::vector<LandmarkCluster> cb = GridClusters(v.fb, v.b.camera, identity);
  const ClusterMatchResult landmarks = MatchClusters(v.fa, ca, v.fb, cb);
  ASSERT_GE(landmarks.clusters.size(), 5u);
  // The keyframe's clusters weak: the same associations (a landmark may have a weak partner).
  for (LandmarkCluster& c : cb) c.weak = true;
  const ClusterMatchResult with_weak_b = MatchClusters(v.fa, ca, v.fb, cb);
  EXPECT_EQ(with_weak_b.clusters.size(), landmarks.clusters.size());
  EXPECT_FALSE(MatchClustersWithMotion(v.fa, ca, v.fb, cb, v.T_b_a, v.b.camera, with_weak_b)
                   .clusters.empty());
  // Weak on both sides: no landmark, no association, in either pass.
  for (LandmarkCluster& c : ca) c.weak = true;
  const ClusterMatchResult none = MatchClusters(v.fa, ca, v.fb, cb);
  EXPECT_TRUE(none.clusters.empty());
  EXPECT_TRUE(
      MatchClustersWithMotion(v.fa, ca, v.fb, cb, v.T_b_a, v.b.camera, none).clusters.empty());
  // The recall counts the landmarks of a only.
  const evaluation::RecallCounts recall = evaluation::EvaluateClusterRecall(
      v.a, v.truth_a, v.fa, ca, v.b, v.truth_b, v.fb, cb, landmarks);
  EXPECT_EQ(recall.in_overlap, 0);
  EXPECT_EQ(recall.matched_correctly + recall.matched_wrongly, 0);
  ca[4].weak = false;
  EXPECT_EQ(evaluation::EvaluateClusterRecall(v.a, v.truth_a, v.fa, ca, v.b, v.truth_b, v.fb, cb,
                                              landmarks)
                .in_overlap,
            1);
  EXPECT_EQ(LandmarkCount(ca), 1);
}

TEST(GuidedClusterMatching, BadClustersAreClearErrors) {
  const TwoViews v = LoopViews(40, 41);
  std::vector<LandmarkCluster> bad(1);
  bad[0].keypoints = {static_cast<int>(v.fa.size())};  // one past the end
  EXPECT_THROW(MatchClustersWithMotion(v.fa, bad, v.fb, bad, v.T_b_a, v.b.camera, {}), InputError);
  // An appearance result that names clusters these views do not have.
  std::vector<LandmarkCluster> one(1);
  one[0].keypoints = {0};
  ClusterMatchResult foreign;
  foreign.clusters.push_back({0, 5, {}});
  EXPECT_THROW(MatchClustersWithMotion(v.fa, one, v.fb, one, v.T_b_a, v.b.camera, foreign),
               InputError);
  // No clusters: no association, not an error.
  EXPECT_TRUE(
      MatchClustersWithMotion(v.fa, {}, v.fb, {}, v.T_b_a, v.b.camera, {}).clusters.empty());
}

}  // namespace
}  // namespace cairn
