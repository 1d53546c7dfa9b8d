// Keypoints on intensity and depth grey images; cluster matching with the seed's three-match rule.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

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

synthetic::SimulatedFrame RubbleView(std::size_t index) {
  synthetic::TrajectoryOptions to;
  to.frames = 40;
  static const Trajectory trajectory = synthetic::TraverseTrajectory(6, to);
  synthetic::SensorConfig sensor;
  sensor.model = synthetic::SensorModel::kNone;
  return synthetic::SimulateFrame(DefaultScene(), PinholeCamera{}, trajectory[index].T_world_body,
                                  trajectory[index].timestamp, sensor, 1);
}

Frame RubbleFrame(std::size_t index) { return RubbleView(index).frame; }

// Strong random texture on the left half of a 640x480 image, the same texture at a third of the
// contrast on the right.
cv::Mat StrongLeftWeakRightImage() {
  cv::Mat image(480, 640, CV_8UC1);
  cv::RNG rng(3);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(image, image, cv::Size(), 2.0);
  cv::Mat right = image.colRange(320, 640);
  right.convertTo(right, CV_8U, 0.35, 83);
  return image;
}

// Keypoints on the right half of StrongLeftWeakRightImage.
int RightHalf(const FeatureSet& f) {
  int n = 0;
  for (const Keypoint& k : f.keypoints) n += k.pixel.x() >= 320.0F ? 1 : 0;
  return n;
}

TEST(DepthToGrey, MapsTheRangeLinearlyAndInvalidToZero) {
  cv::Mat depth(1, 4, CV_32FC1);
  depth.at<float>(0, 0) = 1.0F;
  depth.at<float>(0, 1) = 2.0F;
  depth.at<float>(0, 2) = 3.0F;
  depth.at<float>(0, 3) = 0.0F;
  const cv::Mat grey = DepthToGrey(depth, cv::Mat(), 1.0F, 3.0F);
  EXPECT_EQ(grey.at<unsigned char>(0, 0), 1);
  EXPECT_EQ(grey.at<unsigned char>(0, 1), 128);
  EXPECT_EQ(grey.at<unsigned char>(0, 2), 255);
  EXPECT_EQ(grey.at<unsigned char>(0, 3), 0);
  const cv::Mat automatic = DepthToGrey(depth, cv::Mat());  // range of the valid depths
  EXPECT_EQ(automatic.at<unsigned char>(0, 0), 1);
  EXPECT_EQ(automatic.at<unsigned char>(0, 2), 255);
}

TEST(FeatureDetector, SiftKeypointsCarryTheirDepthPoint) {
  const Frame frame = RubbleFrame(0);
  const FeatureDetector detector;
  const FeatureSet f =
      detector.Detect(IntensityImage(frame), cv::Mat(), frame.depth, cv::Mat(), frame.camera);
  ASSERT_GT(f.size(), 200u) << "the textured rubble scene must give SIFT plenty of keypoints";
  EXPECT_EQ(f.descriptors.rows, static_cast<int>(f.size()));
  EXPECT_EQ(f.descriptors.cols, 128);
  EXPECT_FALSE(f.BinaryDescriptors());
  int with_depth = 0;
  for (const Keypoint& k : f.keypoints) {
    if (!k.has_depth) continue;
    ++with_depth;
    // The point re-projects onto its pixel (within the 3x3 neighbourhood the depth may come from).
    const Eigen::Vector2d uv = frame.camera.Project(k.point_camera);
    EXPECT_NEAR(uv.x(), k.pixel.x(), 1.5);
    EXPECT_NEAR(uv.y(), k.pixel.y(), 1.5);
  }
  EXPECT_GT(with_depth, static_cast<int>(0.8 * f.size()));
}

TEST(FeatureDetector, OrbAndAkazeGiveBinaryDescriptors) {
  const Frame frame = RubbleFrame(0);
  for (DetectorKind kind : {DetectorKind::kOrb, DetectorKind::kAkaze}) {
    FeatureOptions o;
    o.detector = kind;
    o.max_features = 500;
    const FeatureSet f = FeatureDetector(o).Detect(IntensityImage(frame), cv::Mat(), frame.depth,
                                                   cv::Mat(), frame.camera);
    EXPECT_GT(f.size(), 100u) << ToString(kind);
    EXPECT_LE(f.size(), 500u) << ToString(kind);
    EXPECT_TRUE(f.BinaryDescriptors()) << ToString(kind);
  }
}

TEST(FeatureDetector, SpreadBudgetReachesTheWeaklyTexturedHalf) {
  // Strong random texture on the left half, the same texture at a third of the contrast on the
  // right: the strongest 300 keypoints are nearly all on the left; spread over 80 px cells
  // (FeatureOptions::spread_cell_px), the right half keeps most of its keypoints (fewer than its
  // cells' share), and the budget is kept.
  const cv::Mat image = StrongLeftWeakRightImage();
  const PinholeCamera cam;
  FeatureOptions strongest;
  strongest.max_features = 300;
  FeatureOptions spread = strongest;
  spread.spread_cell_px = 80;
  const FeatureSet a =
      FeatureDetector(strongest).Detect(image, cv::Mat(), cv::Mat(), cv::Mat(), cam);
  const FeatureSet b = FeatureDetector(spread).Detect(image, cv::Mat(), cv::Mat(), cv::Mat(), cam);
  ASSERT_EQ(b.size(), 300U);
  EXPECT_EQ(b.descriptors.rows, 300);
  FeatureOptions all = strongest;
  all.max_features = 0;
  const int weak =
      RightHalf(FeatureDetector(all).Detect(image, cv::Mat(), cv::Mat(), cv::Mat(), cam));
  std::printf("right half: %d keypoints; strongest 300: %d, spread: %d\n", weak, RightHalf(a),
              RightHalf(b));
  ASSERT_GE(weak, 20) << "the weak half needs keypoints";
  EXPECT_LT(RightHalf(a), weak / 4) << "the strongest are on the strong half";
  EXPECT_GE(RightHalf(b), weak * 3 / 4) << "spread, the weak half gets most of its keypoints";
  FeatureOptions bad;
  bad.spread_cell_px = -1;
  EXPECT_THROW(FeatureDetector{bad}, InputError);
}

TEST(FeatureDetector, PriorityKeypointsComeFromTheMask) {
  // The same two halves: with the right (weak) half as the priority mask
  // (FeatureOptions::priority_features), the 300 strongest are kept as without it, and after them
  // the strongest of the right half, marked; with an empty mask, or with no more candidates than
  // the budget (priority_candidates), there are none. At full size and with detection_scale 0.5.
  const cv::Mat image = StrongLeftWeakRightImage();
  cv::Mat mask(480, 640, CV_8UC1, cv::Scalar(0));
  mask.colRange(320, 640).setTo(255);
  const PinholeCamera cam;
  auto marked = [](const FeatureSet& f) {
    int n = 0;
    for (const Keypoint& k : f.keypoints) n += k.priority ? 1 : 0;
    return n;
  };
  for (double scale : {1.0, 0.5}) {
    FeatureOptions all;
    all.max_features = 0;
    all.detection_scale = scale;
    const int weak =
        RightHalf(FeatureDetector(all).Detect(image, cv::Mat(), cv::Mat(), cv::Mat(), cam));
    ASSERT_GE(weak, 20) << "the weak half needs keypoints";
    FeatureOptions strongest = all;
    strongest.max_features = 300;
    FeatureOptions prioritised = strongest;
    prioritised.priority_features = weak / 2;
    const FeatureSet a =
        FeatureDetector(strongest).Detect(image, cv::Mat(), cv::Mat(), cv::Mat(), cam);
    const FeatureSet b =
        FeatureDetector(prioritised).Detect(image, cv::Mat(), cv::Mat(), cv::Mat(), cam, mask);
    std::printf(
        "scale %.1f: right half %d keypoints; strongest 300: %d, with %d priority ones: %d\n",
        scale, weak, RightHalf(a), weak / 2, RightHalf(b));
    ASSERT_EQ(a.size(), 300U);
    ASSERT_EQ(b.size(), 300U + weak / 2);
    EXPECT_EQ(b.descriptors.rows, static_cast<int>(b.size()));
    EXPECT_EQ(marked(b), weak / 2);
    // The budget is kept as without priority (the same keypoints; OpenCV's cap orders them its own
    // way).
    auto pixels = [](const FeatureSet& f, std::size_t n) {
      std::set<std::pair<float, float>> set;
      for (std::size_t i = 0; i < n; ++i)
        set.insert({f.keypoints[i].pixel.x(), f.keypoints[i].pixel.y()});
      return set;
    };
    EXPECT_EQ(pixels(b, 300), pixels(a, 300));
    for (std::size_t i = 0; i < b.size(); ++i) {
      EXPECT_EQ(b.keypoints[i].priority, i >= 300) << i;
      // (a keypoint within half a pixel of the mask's edge may fall on either side of it)
      if (i >= 300)
        EXPECT_GE(b.keypoints[i].pixel.x(), 319.0F) << "priority keypoints lie in the mask";
    }
    EXPECT_LT(RightHalf(a), weak / 4) << "the strongest are on the strong half";
    const FeatureSet c =
        FeatureDetector(prioritised).Detect(image, cv::Mat(), cv::Mat(), cv::Mat(), cam);
    EXPECT_EQ(c.size(), 300U) << "no mask, no priority";
    EXPECT_EQ(marked(c), 0);
    // Among candidates (FeatureOptions::priority_candidates, described in one pass): as many as
    // there are detections give the same selection; only the strongest 300 leave none.
    FeatureOptions every_candidate = prioritised;
    every_candidate.priority_candidates = 100000;
    FeatureOptions few_candidates = prioritised;
    few_candidates.priority_candidates = 300;
    const FeatureSet d =
        FeatureDetector(every_candidate).Detect(image, cv::Mat(), cv::Mat(), cv::Mat(), cam, mask);
    const FeatureSet e =
        FeatureDetector(few_candidates).Detect(image, cv::Mat(), cv::Mat(), cv::Mat(), cam, mask);
    ASSERT_EQ(d.size(), b.size());
    EXPECT_EQ(d.descriptors.rows, static_cast<int>(d.size()));
    EXPECT_EQ(pixels(d, d.size()), pixels(b, b.size()));
    EXPECT_EQ(e.size(), 300U);
    EXPECT_EQ(marked(e), 0);
  }
  FeatureOptions bad;
  bad.priority_features = -1;
  EXPECT_THROW(FeatureDetector{bad}, InputError);
  bad.priority_features = 10;
  bad.priority_candidates = -1;
  EXPECT_THROW(FeatureDetector{bad}, InputError);
  const FeatureDetector detector;
  EXPECT_THROW(
      detector.Detect(image, cv::Mat(), cv::Mat(), cv::Mat(), cam, cv::Mat(10, 10, CV_8UC1)),
      InputError);
}

TEST(KeypointRecall, CountsOnlyTheGivenSubset) {
  // Two frames of the rubble traverse: the recall of single-keypoint matching over all keypoints,
  // and over the first half only (the keypoints that were matched), whose overlap is smaller.
  const synthetic::SimulatedFrame view_a = RubbleView(0), view_b = RubbleView(1);
  const Frame& a = view_a.frame;
  const Frame& b = view_b.frame;
  const FeatureDetector detector;
  const FeatureSet fa = detector.Detect(IntensityImage(a), cv::Mat(), a.depth, cv::Mat(), a.camera);
  const FeatureSet fb = detector.Detect(IntensityImage(b), cv::Mat(), b.depth, cv::Mat(), b.camera);
  std::vector<int> half(fa.size() / 2);
  std::iota(half.begin(), half.end(), 0);
  const std::vector<KeypointMatch> matches = MatchKeypoints(fa, half, fb, {});
  const evaluation::RecallCounts all =
      evaluation::EvaluateKeypointRecall(a, view_a.truth, fa, b, view_b.truth, fb, matches);
  const evaluation::RecallCounts subset =
      evaluation::EvaluateKeypointRecall(a, view_a.truth, fa, b, view_b.truth, fb, matches, half);
  EXPECT_GT(subset.in_overlap, 0);
  EXPECT_LT(subset.in_overlap, all.in_overlap);
  EXPECT_EQ(subset.matched_correctly, all.matched_correctly) << "the matches are all in the subset";
  EXPECT_GT(subset.Recall(), all.Recall());
  EXPECT_THROW(evaluation::EvaluateKeypointRecall(a, view_a.truth, fa, b, view_b.truth, fb, matches,
                                                  {static_cast<int>(fa.size())}),
               InputError);
}

TEST(FeatureDetector, BadImagesAreClearErrors) {
  const FeatureDetector detector;
  const PinholeCamera cam;
  const cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(0));
  try {
    detector.Detect(grey, cv::Mat(), cv::Mat(240, 320, CV_32FC1), cv::Mat(), cam);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("depth image is 320x240"), std::string::npos) << e.what();
  }
  EXPECT_THROW(detector.Detect(cv::Mat(), cv::Mat(), cv::Mat(), cv::Mat(), cam), InputError);
  EXPECT_THROW(detector.Detect(cv::Mat(480, 640, CV_32FC1), cv::Mat(), cv::Mat(), cv::Mat(), cam),
               InputError);
  EXPECT_FALSE(DetectorKindFromString("surf"));
  EXPECT_EQ(DetectorKindFromString("orb"), DetectorKind::kOrb);
  // A black image has no keypoints, and that is not an error.
  EXPECT_TRUE(detector.Detect(grey, cv::Mat(), cv::Mat(), cv::Mat(), cam).empty());
}

// Two clusters per frame: the left and right halves of the image.
std::vector<LandmarkCluster> HalvesClusters(const FeatureSet& f, int width) {
  std::vector<LandmarkCluster> clusters(2);
  for (std::size_t i = 0; i < f.size(); ++i)
    clusters[f.keypoints[i].pixel.x() < width / 2 ? 0 : 1].keypoints.push_back(static_cast<int>(i));
  clusters[1].id = 1;
  return clusters;
}

TEST(ClusterMatching, AssociatesClustersWithAtLeastThreeMatchesAndDropsDisagreeingOnes) {
  const Frame a = RubbleFrame(0);
  const Frame b = RubbleFrame(10);  // 10 frames later along the slow traverse
  const FeatureDetector detector;
  const FeatureSet fa = detector.Detect(IntensityImage(a), cv::Mat(), a.depth, cv::Mat(), a.camera);
  const FeatureSet fb = detector.Detect(IntensityImage(b), cv::Mat(), b.depth, cv::Mat(), b.camera);
  const auto ca = HalvesClusters(fa, a.image.cols);
  // Frame b's clusters swapped: cluster 0 = right half.
  auto cb = HalvesClusters(fb, b.image.cols);
  std::swap(cb[0].keypoints, cb[1].keypoints);
  const ClusterMatchResult r = MatchClusters(fa, ca, fb, cb);
  ASSERT_EQ(r.clusters.size(), 2u);
  for (const ClusterMatch& m : r.clusters) {
    EXPECT_EQ(m.cluster_b, 1 - m.cluster_a) << "the halves are swapped in frame b";
    EXPECT_GE(m.matches.size(), 3u);
  }
  EXPECT_EQ(r.candidate_matches, static_cast<int>(r.AllMatches().size()) + r.dropped_disagreeing);
  // Every supporting match is geometrically right: the slow traverse moves pixels by a few px.
  int far = 0;
  for (const KeypointMatch& m : r.AllMatches())
    far += (fa.keypoints[m.a].pixel - fb.keypoints[m.b].pixel).norm() > 40.0F ? 1 : 0;
  EXPECT_LE(far, static_cast<int>(0.05 * r.AllMatches().size()) + 1);
}

TEST(ClusterMatching, FewerThanThreeMatchesIsNoAssociation) {
  const Frame a = RubbleFrame(0);
  const FeatureDetector detector;
  const FeatureSet fa = detector.Detect(IntensityImage(a), cv::Mat(), a.depth, cv::Mat(), a.camera);
  ASSERT_GT(fa.size(), 10u);
  // Cluster with two keypoints only, matched against the same frame.
  std::vector<LandmarkCluster> tiny(1);
  tiny[0].keypoints = {0, 1};
  const ClusterMatchResult r = MatchClusters(fa, tiny, fa, HalvesClusters(fa, a.image.cols));
  EXPECT_TRUE(r.clusters.empty());
  EXPECT_EQ(r.dropped_disagreeing, r.candidate_matches);
}

TEST(ClusterMatching, DescriptorTypesMustAgree) {
  const Frame a = RubbleFrame(0);
  FeatureOptions orb;
  orb.detector = DetectorKind::kOrb;
  const FeatureSet sift =
      FeatureDetector().Detect(IntensityImage(a), cv::Mat(), a.depth, cv::Mat(), a.camera);
  const FeatureSet binary =
      FeatureDetector(orb).Detect(IntensityImage(a), cv::Mat(), a.depth, cv::Mat(), a.camera);
  EXPECT_THROW(MatchKeypoints(sift, {}, binary, {}), InputError);
  EXPECT_THROW(DescriptorIndex(sift, {0, 1, 2}).Match(binary, {0, 1}), InputError);
}

TEST(DescriptorIndex, ReusedForManyViewsMatchesLikeMatchKeypoints) {
  const Frame a = RubbleFrame(0);
  const FeatureDetector detector;
  const FeatureSet fa = detector.Detect(IntensityImage(a), cv::Mat(), a.depth, cv::Mat(), a.camera);
  ASSERT_GT(fa.size(), 100u);
  std::vector<int> even, odd;
  for (int i = 0; i < static_cast<int>(fa.size()); ++i) (i % 2 == 0 ? even : odd).push_back(i);
  // The index over the even keypoints, reused for two queries.
  const DescriptorIndex index(fa, even);
  EXPECT_EQ(index.size(), even.size());
  for (int round = 0; round < 2; ++round) {
    const std::vector<KeypointMatch> self = index.Match(fa, even);
    // A keypoint's own descriptor is its nearest neighbour (distance 0): matched to itself unless a
    // duplicate (SIFT repeats a keypoint per dominant orientation) fails the ratio test.
    ASSERT_GT(self.size(), even.size() / 2);
    for (const KeypointMatch& m : self) {
      EXPECT_EQ(m.a, m.b);
      EXPECT_FLOAT_EQ(m.distance, 0.0F);
    }
  }
  // Indices refer to the full feature set on both sides, as MatchKeypoints' do.
  const std::vector<KeypointMatch> cross = index.Match(fa, odd);
  const std::vector<KeypointMatch> reference = MatchKeypoints(fa, odd, fa, even);
  for (const KeypointMatch& m : cross) {
    EXPECT_EQ(m.a % 2, 1);
    EXPECT_EQ(m.b % 2, 0);
  }
  // Approximate search with randomised trees: the two runs agree on nearly every match.
  std::set<std::pair<int, int>> pairs;
  for (const KeypointMatch& m : reference) pairs.insert({m.a, m.b});
  int common = 0;
  for (const KeypointMatch& m : cross) common += pairs.count({m.a, m.b}) > 0 ? 1 : 0;
  EXPECT_GE(common,
            static_cast<int>(0.9 * static_cast<double>(std::min(cross.size(), reference.size()))));
  // Explicit subsets: empty is nothing, out of range is an error.
  EXPECT_TRUE(index.Match(fa, {}).empty());
  EXPECT_EQ(DescriptorIndex(fa, {}).size(), 0u);
  EXPECT_TRUE(DescriptorIndex(fa, {}).Match(fa, even).empty());
  EXPECT_THROW(DescriptorIndex(fa, {static_cast<int>(fa.size())}), InputError);
  EXPECT_THROW(index.Match(fa, {-1}), InputError);
}

}  // namespace
TEST(DescriptorIndex, BuildDependsOnTheDescriptorsOnlyNotOnTheThreadsRandomState) {
  // FLANN draws its randomised trees from cv::theRNG(): without a fixed seed an index built after
  // other OpenCV work matched differently from one built first.
  const Frame a = RubbleFrame(0), b = RubbleFrame(3);
  const FeatureDetector detector;
  const FeatureSet fa = detector.Detect(IntensityImage(a), cv::Mat(), a.depth, cv::Mat(), a.camera);
  const FeatureSet fb = detector.Detect(IntensityImage(b), cv::Mat(), b.depth, cv::Mat(), b.camera);
  ASSERT_GT(fa.size(), 100u);
  ASSERT_GT(fb.size(), 100u);
  std::vector<int> all_a(fa.size()), all_b(fb.size());
  std::iota(all_a.begin(), all_a.end(), 0);
  std::iota(all_b.begin(), all_b.end(), 0);
  const auto matches_after = [&](int draws) {
    for (int i = 0; i < draws; ++i) cv::theRNG().next();
    cv::RNG before = cv::theRNG();
    const DescriptorIndex index(fb, all_b, /*flann_checks=*/8);  // few checks: the trees matter
    cv::RNG after = cv::theRNG();
    EXPECT_EQ(before.next(), after.next()) << "the thread's generator is left as it was";
    std::vector<std::pair<int, int>> pairs;
    for (const KeypointMatch& m : index.Match(fa, all_a)) pairs.emplace_back(m.a, m.b);
    return pairs;
  };
  const auto first = matches_after(0);
  ASSERT_GT(first.size(), 20u);
  EXPECT_EQ(matches_after(1), first);
  EXPECT_EQ(matches_after(12345), first);
}

}  // namespace cairn
