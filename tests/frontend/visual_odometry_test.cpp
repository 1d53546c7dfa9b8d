// The frontend pipeline on synthetic sequences with exact ground truth: drift, keyframe policy,
// fallbacks and bad frames.

#include <cmath>

#include <cstdlib>
#include <set>
#include <utility>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/evaluation/recall_observer.h"
#include "cairn/frontend/depth_clusters.h"
#include "cairn/frontend/depth_time_compensation.h"
#include "cairn/frontend/frame_detail_observer.h"
#include "cairn/frontend/visual_odometry.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

const synthetic::Scene& DefaultScene() {
  static const synthetic::Scene scene = synthetic::GenerateRubbleScene(synthetic::SceneOptions{});
  return scene;
}

synthetic::SimulatedFrame SyntheticFrame(const StampedPose& pose, synthetic::SensorModel model,
                                         std::uint64_t seed) {
  synthetic::SensorConfig sensor;
  sensor.model = model;
  return synthetic::SimulateFrame(DefaultScene(), PinholeCamera{}, pose.T_world_body,
                                  pose.timestamp, sensor, seed);
}

// The simulated frame's sensor data through the odometry (its truth stays beside it).
OdometryFrameResult Process(VisualOdometry& odometry, const synthetic::SimulatedFrame& simulated) {
  return odometry.Process(simulated.frame);
}

double PathLength(const Trajectory& t) {
  double length = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    length += (t[i].T_world_body.translation - t[i - 1].T_world_body.translation).norm();
  return length;
}

// Runs the odometry over `truth` and returns the final position error, in the first pose's frame.
double FinalPositionError(const Trajectory& truth, synthetic::SensorModel model,
                          OdometryOptions options, int* fallbacks, int* keyframes) {
  VisualOdometry odometry(options);
  Pose3 T_world_camera;
  *fallbacks = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const OdometryFrameResult r = Process(odometry, SyntheticFrame(truth[i], model, 100 + i));
    T_world_camera = r.T_world_camera;
    if (!r.fallback_reason.empty()) ++*fallbacks;
  }
  *keyframes = static_cast<int>(odometry.Keyframes().size());
  const Pose3 T_first_last_truth = truth.front().T_world_body.inverse() * truth.back().T_world_body;
  return (T_world_camera.translation - T_first_last_truth.translation).norm();
}

TEST(VisualOdometry, KinectTraverseDriftsLessThanTwoPercentOfThePath) {
  synthetic::TrajectoryOptions to;
  to.frames = 45;
  to.speed = 0.10;  // faster than the seed's robot, so that keyframes change within the test
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  int fallbacks = 0, keyframes = 0;
  const double error =
      FinalPositionError(truth, synthetic::SensorModel::kKinect, {}, &fallbacks, &keyframes);
  const double length = PathLength(truth);
  EXPECT_LT(error, 0.02 * length) << "error " << error << " m over " << length << " m";
  EXPECT_EQ(fallbacks, 0);
  EXPECT_GE(keyframes, 1);
}

// Two views 0.41 m apart along a straight side of the 300-frame loop (the camera moves sideways,
// about a third of the keyframe's view has left the image). The per-frame errors of the synthetic
// sequences grew with such baselines while the source points outside the keyframe's view were
// pulled to its border in ICP (here 8.3 mm and 0.34 deg with the former ICP settings: all target
// points, least squares, equal weights); now 0.9 mm and 0.01 deg.
TEST(VisualOdometry, SidewaysBaselineIsRegisteredWithoutBias) {
  // FLANN's randomised kd-trees draw from std::rand (and OpenCV's RNG): without a fixed state the
  // outcome depended on the tests run before. Over 12 std::srand states this pair was registered
  // within 0.40-0.50 mm in 10 and 2.8 mm in 2 with region_requires_depth_members and
  // min_cluster_keypoints 3; with false / 6, in 11 and 4.6 mm in 1 (measured before the defaults
  // became false / 10 with the foreground's extra keypoints; the bound below holds with them).
  std::srand(1);
  cv::theRNG().state = 1;
  synthetic::TrajectoryOptions to;
  to.frames = 300;
  const Trajectory loop = synthetic::LoopTrajectory(DefaultScene().room_size, to);
  const StampedPose& keyframe = loop[209];
  const StampedPose& frame = loop[217];
  VisualOdometry odometry;
  Process(odometry, SyntheticFrame(keyframe, synthetic::SensorModel::kKinect, 309));
  const OdometryFrameResult r =
      Process(odometry, SyntheticFrame(frame, synthetic::SensorModel::kKinect, 317));
  ASSERT_EQ(r.registration, Registration::kKeyframe);
  const Pose3 T_truth = keyframe.T_world_body.inverse() * frame.T_world_body;
  const Pose3 error = T_truth.inverse() * r.T_world_camera;
  ASSERT_GT(T_truth.translation.norm(), 0.4);
  EXPECT_LT((r.T_world_camera.translation - T_truth.translation).norm(), 1.5e-3);
  EXPECT_LT(error.angle(), 0.08 * M_PI / 180.0);
}

TEST(VisualOdometry, StaticCameraStaysOnOneKeyframe) {
  synthetic::TrajectoryOptions to;
  to.frames = 1;
  const StampedPose pose = synthetic::TraverseTrajectory(6, to)[0];
  VisualOdometry odometry;
  for (int i = 0; i < 5; ++i) {
    StampedPose p = pose;
    p.timestamp = i / 30.0;
    const OdometryFrameResult r =
        Process(odometry, SyntheticFrame(p, synthetic::SensorModel::kNone, 1));
    EXPECT_EQ(r.keyframe_id, 0);
    EXPECT_LT(r.T_world_camera.translation.norm(), 1e-3);
    EXPECT_TRUE(r.fallback_reason.empty()) << r.fallback_reason;
  }
  EXPECT_EQ(odometry.Keyframes().size(), 1u);
}

TEST(VisualOdometry, FewMatchesStartANewKeyframeWithAConstraintFromThePreviousOne) {
  synthetic::TrajectoryOptions to;
  to.frames = 4;
  to.speed = 0.2;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  OdometryOptions options;
  options.keyframe_min_matches =
      100000;  // every registered frame falls below: always a new keyframe
  VisualOdometry odometry(options);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const OdometryFrameResult r =
        Process(odometry, SyntheticFrame(truth[i], synthetic::SensorModel::kNone, 1));
    EXPECT_TRUE(r.is_keyframe);
    EXPECT_EQ(r.keyframe_id, static_cast<int>(i));
  }
  const auto& kfs = odometry.Keyframes();
  ASSERT_EQ(kfs.size(), truth.size());
  EXPECT_FALSE(kfs[0].constraint_from_previous.has_value());
  for (std::size_t i = 1; i < kfs.size(); ++i) {
    ASSERT_TRUE(kfs[i].constraint_from_previous.has_value());
    const Constraint3& c = *kfs[i].constraint_from_previous;
    EXPECT_EQ(c.from, static_cast<VertexId>(i - 1));
    EXPECT_EQ(c.to, static_cast<VertexId>(i));
    EXPECT_FALSE(kfs[i].constraint_is_fallback);
    const Pose3 T_truth = truth[i - 1].T_world_body.inverse() * truth[i].T_world_body;
    EXPECT_LT((c.T_from_to.translation - T_truth.translation).norm(), 2e-3);
    EXPECT_GT(c.information.diagonal().minCoeff(), 0.0);
  }
}

TEST(VisualOdometry, DepthlessFrameFallsBackToConstantVelocityAndIsMarked) {
  synthetic::TrajectoryOptions to;
  to.frames = 3;
  to.speed = 0.1;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  VisualOdometry odometry;
  Process(odometry, SyntheticFrame(truth[0], synthetic::SensorModel::kNone, 1));
  Process(odometry, SyntheticFrame(truth[1], synthetic::SensorModel::kNone, 1));
  synthetic::SimulatedFrame dark = SyntheticFrame(truth[2], synthetic::SensorModel::kNone, 1);
  dark.frame.image.setTo(cv::Scalar::all(0));
  dark.frame.depth.setTo(cv::Scalar(0));
  const OdometryFrameResult r = Process(odometry, dark);
  EXPECT_EQ(r.registration, Registration::kConstantVelocity);
  EXPECT_FALSE(r.fallback_reason.empty());
  EXPECT_TRUE(r.is_keyframe);
  ASSERT_TRUE(odometry.Keyframes().back().constraint_is_fallback);
  // Constant velocity from frames 0 -> 1 predicts frame 2 of a uniform traverse.
  const Pose3 T_first_truth = truth[0].T_world_body.inverse() * truth[2].T_world_body;
  EXPECT_LT((r.T_world_camera.translation - T_first_truth.translation).norm(), 5e-3);
}

TEST(VisualOdometry, DarkTraverseIsTrackedByDsig) {
  synthetic::TrajectoryOptions to;
  to.frames = 12;
  to.speed = 0.15;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  VisualOdometry odometry;  // SIFT mode, dSig fallback on
  Pose3 T_world_camera;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    synthetic::SimulatedFrame dark =
        SyntheticFrame(truth[i], synthetic::SensorModel::kKinect, 7 + i);
    dark.frame.image.setTo(cv::Scalar::all(0));  // no light: only the range image is left
    const OdometryFrameResult r = Process(odometry, dark);
    if (i > 0) {
      EXPECT_TRUE(r.used_dsig) << "frame " << i;
      EXPECT_NE(r.registration, Registration::kConstantVelocity) << r.fallback_reason;
      EXPECT_NE(r.fallback_reason.find("registered by dSig"), std::string::npos)
          << r.fallback_reason;
    }
    T_world_camera = r.T_world_camera;
  }
  const Pose3 T_first_last = truth.front().T_world_body.inverse() * truth.back().T_world_body;
  const double length = PathLength(truth);
  EXPECT_LT((T_world_camera.translation - T_first_last.translation).norm(), 0.02 * length)
      << "path " << length << " m";
}

// Clusters are extracted where they are used (keyframes, every frame for an observer that wants
// them, such as the frame detail); the registration does not depend on them.
TEST(VisualOdometry, ClustersOnKeyframesAndForObservers) {
  synthetic::TrajectoryOptions to;
  to.frames = 4;
  to.speed = 0.05;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  OdometryOptions options;
  VisualOdometry lazy(options), detailed(options);
  FrameDetailObserver detail_observer(options.ransac.inlier_threshold_m);
  detailed.AddObserver(&detail_observer);
  options.clusters_every_frame = true;
  VisualOdometry eager(options);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const synthetic::SimulatedFrame frame =
        SyntheticFrame(truth[i], synthetic::SensorModel::kNone, 1);
    const OdometryFrameResult a = lazy.Process(frame.frame);
    const OdometryFrameResult b = eager.Process(frame.frame);
    const OdometryFrameResult c = detailed.Process(frame.frame);
    EXPECT_GT(b.clusters, 0) << "frame " << i;
    EXPECT_EQ(c.clusters, b.clusters) << "frame " << i;
    if (a.is_keyframe) {
      EXPECT_EQ(a.clusters, b.clusters) << "frame " << i;
      EXPECT_FALSE(lazy.Keyframes().back().clusters.empty());
    } else {
      EXPECT_EQ(a.clusters, 0) << "frame " << i;
      EXPECT_EQ(a.matched_clusters, 0);
      EXPECT_GT(b.matched_clusters, 0);
    }
    EXPECT_EQ(a.is_keyframe, b.is_keyframe);
    EXPECT_EQ(a.is_keyframe, c.is_keyframe);
    EXPECT_LT((a.T_world_camera.translation - b.T_world_camera.translation).norm(), 1e-3);
    EXPECT_LT((a.T_world_camera.translation - c.T_world_camera.translation).norm(), 1e-3);
    // The detail has the frame's clusters and its matches to the keyframe.
    const OdometryFrameDetail& detail = detail_observer.Last();
    EXPECT_EQ(LandmarkCount(detail.clusters), b.clusters) << "frame " << i;
    EXPECT_EQ(static_cast<int>(detail.clusters.size()), b.clusters + b.clustering.weak_clusters)
        << "frame " << i;
    EXPECT_EQ(detail.clustering.keypoints_kept, b.clustering.keypoints_kept);
    if (i == 0) {
      EXPECT_EQ(detail.reference_keyframe, -1);
      continue;
    }
    const std::vector<KeypointMatch> matches = detail.cluster_matches.AllMatches();
    EXPECT_GE(matches.size(), 3u) << "frame " << i;  // at least one cluster association
    EXPECT_GT(detail.inlier_matches.size(), matches.size() / 2) << "frame " << i;
    for (int k : detail.inlier_matches) {
      ASSERT_GE(k, 0);
      ASSERT_LT(k, static_cast<int>(matches.size()));
    }
  }
}

// Recall comes from the truth the caller gives beside each frame (FrameTruth), never from the
// odometry: without an observer nothing is evaluated; with one, every frame after the first is
// evaluated against its keyframe, and the poses are those of the odometry without it.
TEST(VisualOdometry, RecallObserverUsesTheTruthGivenBesideTheFrame) {
  synthetic::TrajectoryOptions to;
  to.frames = 4;
  to.speed = 0.05;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  OdometryOptions options;
  VisualOdometry plain(options), evaluated(options);
  evaluation::RecallObserver recall(options);
  evaluated.AddObserver(&recall);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const synthetic::SimulatedFrame simulated =
        SyntheticFrame(truth[i], synthetic::SensorModel::kKinect, 3 + i);
    const Frame& frame = simulated.frame;
    const FrameTruth& frame_truth = simulated.truth;
    ASSERT_TRUE(frame_truth.HasLabels());
    recall.Expect(frame_truth);
    const OdometryFrameResult a = plain.Process(frame);
    const OdometryFrameResult b = evaluated.Process(frame);
    EXPECT_EQ(a.T_world_camera.translation, b.T_world_camera.translation) << "frame " << i;
    EXPECT_EQ(recall.Last().keypoint.has_value(), i > 0) << "frame " << i;
    EXPECT_EQ(recall.Last().cluster.has_value(), i > 0) << "frame " << i;
  }
  // Seed 000 reports 85 % for the clusters; these are small, easy steps.
  EXPECT_GT(recall.Totals().cluster.in_overlap, 0);
  EXPECT_GT(recall.Totals().cluster.Recall(), 0.5);
  EXPECT_GT(recall.Totals().keypoint.Recall(), 0.2);
}

// The keyframe store's bound: only the last keyframes_with_images keyframes keep their colour and
// depth images; every keyframe keeps its features, clusters, pose and constraint.
TEST(VisualOdometry, KeyframeStoreKeepsImagesOfTheLastKeyframesOnly) {
  synthetic::TrajectoryOptions to;
  to.frames = 6;
  to.speed = 0.05;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  OdometryOptions options;
  options.keyframe_min_matches = 1000000;  // every frame becomes a keyframe
  options.keyframe_store.keyframes_with_images = 2;
  VisualOdometry odometry(options);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    Process(odometry, SyntheticFrame(truth[i], synthetic::SensorModel::kNone, 5 + i));
    const std::vector<OdometryKeyframe>& kfs = odometry.Keyframes();
    std::size_t with_images = 0;
    for (std::size_t k = 0; k < kfs.size(); ++k) {
      EXPECT_EQ(kfs[k].id, static_cast<int>(k));
      EXPECT_FALSE(kfs[k].features.empty()) << "keyframe " << k;
      EXPECT_EQ(kfs[k].constraint_from_previous.has_value(), k > 0);
      const bool recent = k + 2 >= kfs.size();
      EXPECT_EQ(kfs[k].HasImages(), recent) << "keyframe " << k << " of " << kfs.size();
      with_images += kfs[k].HasImages() ? 1 : 0;
    }
    EXPECT_LE(with_images, 2u);
  }
  ASSERT_GT(odometry.Keyframes().size(), 3u) << "the test needs keyframes beyond the bound";
  // The bytes reported hold the two keyframes' images and every keyframe's descriptors.
  std::size_t images = 0, descriptors = 0;
  for (const OdometryKeyframe& kf : odometry.Keyframes()) {
    images += kf.image.total() * kf.image.elemSize() + kf.depth.total() * kf.depth.elemSize();
    descriptors += kf.features.descriptors.total() * kf.features.descriptors.elemSize();
  }
  EXPECT_GT(images, 0u);
  EXPECT_GT(odometry.keyframe_store().Bytes(), images + descriptors);
}

// The store's byte budget: beyond max_bytes the oldest keyframes release their keypoints and
// descriptors, the last one always keeps them, and Bytes() stays within the budget.
TEST(KeyframeStore, ByteBudgetReleasesTheOldestFeatures) {
  const auto keyframe = [](int id) {
    OdometryKeyframe kf;
    kf.id = id;
    kf.features.keypoints.resize(1000);
    kf.features.descriptors = cv::Mat(1000, 128, CV_32F, cv::Scalar(0));  // 512 000 bytes
    kf.clusters.resize(3);
    kf.image = cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0));
    kf.depth = cv::Mat(48, 64, CV_32FC1, cv::Scalar(1.0F));
    return kf;
  };
  const std::size_t one = keyframe(0).Bytes();
  KeyframeStoreOptions options;
  options.keyframes_with_images = 1;
  options.max_bytes = 3 * one + one / 2;
  KeyframeStore store(options);
  for (int id = 0; id < 20; ++id) {
    store.Add(keyframe(id));
    EXPECT_LE(store.Bytes(), options.max_bytes) << "after keyframe " << id;
    std::size_t sum = 0;
    for (const OdometryKeyframe& kf : store.All()) sum += kf.Bytes();
    EXPECT_EQ(store.Bytes(), sum);
  }
  EXPECT_EQ(store.size(), 20u);
  EXPECT_GE(store.KeyframesWithFeatures(), 3u);
  EXPECT_LE(store.KeyframesWithFeatures(), 4u);
  EXPECT_TRUE(store.back().HasFeatures());
  EXPECT_TRUE(store.back().HasImages());
  EXPECT_FALSE(store.All().front().HasFeatures());
  EXPECT_FALSE(store.All()[18].HasImages());
  EXPECT_EQ(store.All().front().clusters.size(), 3u) << "clusters stay";
  EXPECT_THROW(store.Add(keyframe(7)), InputError) << "ids in order";
}

// The priority keypoints (FeatureOptions::priority_features) are for the clusters: the
// registration matches the same keypoints with or without them (in another order, so FLANN's
// approximate search differs a little; the ICP, which runs on the clusters' points, is off here),
// and the clusters hold more keypoints with them, all on the depth foreground.
TEST(VisualOdometry, PriorityKeypointsFeedTheClustersNotTheRegistration) {
  synthetic::TrajectoryOptions to;
  to.frames = 3;
  to.speed = 0.05;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  OdometryOptions with;
  with.refine_with_icp = false;
  with.clusters_every_frame = true;
  ASSERT_GT(with.features.priority_features, 0) << "the default has priority keypoints";
  OdometryOptions without = with;
  without.features.priority_features = 0;
  VisualOdometry a(with), b(without);
  FrameDetailObserver detail_a(with.ransac.inlier_threshold_m),
      detail_b(without.ransac.inlier_threshold_m);
  a.AddObserver(&detail_a);
  b.AddObserver(&detail_b);
  int more_kept = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const synthetic::SimulatedFrame frame =
        SyntheticFrame(truth[i], synthetic::SensorModel::kKinect, 7 + i);
    const OdometryFrameResult ra = Process(a, frame);
    const OdometryFrameResult rb = Process(b, frame);
    EXPECT_NEAR(ra.keypoint_matches, rb.keypoint_matches, 0.02 * rb.keypoint_matches)
        << "frame " << i;
    EXPECT_NEAR(ra.inliers, rb.inliers, 0.02 * rb.inliers) << "frame " << i;
    EXPECT_LT((ra.T_world_camera.translation - rb.T_world_camera.translation).norm(), 2e-4)
        << "frame " << i;
    more_kept += ra.clustering.keypoints_kept > rb.clustering.keypoints_kept ? 1 : 0;
    const OdometryFrameDetail& detail = detail_a.Last();
    std::set<std::pair<float, float>> registered_with, registered_without;
    for (const Keypoint& k : detail.features.keypoints)
      if (!k.priority) registered_with.insert({k.pixel.x(), k.pixel.y()});
    for (const Keypoint& k : detail_b.Last().features.keypoints)
      registered_without.insert({k.pixel.x(), k.pixel.y()});
    EXPECT_EQ(registered_with, registered_without) << "frame " << i;
    const cv::Mat foreground = DepthForegroundMask(frame.frame, with.clusters);
    int priority = 0;
    for (const Keypoint& k : detail.features.keypoints) {
      if (!k.priority) continue;
      ++priority;
      const int u = static_cast<int>(std::lround(k.pixel.x())),
                v = static_cast<int>(std::lround(k.pixel.y()));
      EXPECT_NE(foreground.at<unsigned char>(v, u), 0) << "a priority keypoint off the foreground";
    }
    EXPECT_GT(priority, 100) << "frame " << i;
    EXPECT_LE(priority, with.features.priority_features);
  }
  EXPECT_EQ(more_kept, static_cast<int>(truth.size()))
      << "the clusters keep more keypoints on every frame";
}

TEST(VisualOdometry, BadFramesAreClearErrors) {
  VisualOdometry odometry;
  Frame empty;
  empty.source = "frame-7.png";
  try {
    odometry.Process(empty);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame-7.png"), std::string::npos) << e.what();
  }
  Frame mismatched;
  mismatched.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0));
  mismatched.depth = cv::Mat(240, 320, CV_32FC1, cv::Scalar(1.0F));
  try {
    odometry.Process(mismatched);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("differ in size"), std::string::npos) << e.what();
  }
  Frame wrong_type;
  wrong_type.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0));
  wrong_type.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(0));
  EXPECT_THROW(odometry.Process(wrong_type), InputError);
  EXPECT_TRUE(odometry.Keyframes().empty()) << "a rejected frame changes nothing";
}

}  // namespace
}  // namespace cairn

namespace cairn {
namespace {

// Out and back along a straight line (3 cm a frame), every frame a keyframe: the last one is
// where the first was, inside the covisibility window, so it is registered to every earlier
// keyframe within the bounds, the first among them, each constraint matching the truth.
TEST(VisualOdometry, CovisibilityWindowConstrainsAReturnToTheStart) {
  synthetic::TrajectoryOptions to;
  to.frames = 4;
  to.speed = 0.9;  // m/s at 30 fps: 3 cm a frame
  to.wobble = false;
  const Trajectory out = synthetic::TraverseTrajectory(6, to);
  Trajectory truth = out;
  for (int i = 2; i >= 0; --i)
    truth.push_back({out.back().timestamp + (3 - i) / 30.0, out[i].T_world_body});
  OdometryOptions options;
  options.keyframe_min_matches = 100000;  // every frame a keyframe
  options.covisibility.window_keyframes = 6;
  VisualOdometry odometry(options);
  for (std::size_t i = 0; i < truth.size(); ++i)
    Process(odometry, SyntheticFrame(truth[i], synthetic::SensorModel::kNone, 1));
  const auto& kfs = odometry.Keyframes();
  ASSERT_EQ(kfs.size(), truth.size());
  EXPECT_TRUE(kfs[0].covisibility_constraints.empty());
  EXPECT_TRUE(kfs[1].covisibility_constraints.empty());  // its window holds its predecessor only
  const OdometryKeyframe& last = kfs.back();
  std::set<VertexId> from;
  for (const Constraint3& c : last.covisibility_constraints) {
    from.insert(c.from);
    EXPECT_EQ(c.to, last.id);
    EXPECT_NE(c.from, last.id - 1);  // the predecessor is the chain's constraint
    const Pose3 T_truth =
        truth[static_cast<std::size_t>(c.from)].T_world_body.inverse() * truth.back().T_world_body;
    EXPECT_LT((c.T_from_to.translation - T_truth.translation).norm(), 2e-3) << "from " << c.from;
    EXPECT_LT((T_truth.inverse() * c.T_from_to).angle(), 2e-3) << "from " << c.from;
    EXPECT_GT(c.information.diagonal().minCoeff(), 0.0);
  }
  EXPECT_EQ(from.count(0), 1u) << "the return to the start is not constrained to keyframe 0";
  EXPECT_GE(last.covisibility_constraints.size(), 4u);  // keyframes 0..4 all see the start
}

// Window 1 is the chain: no keyframe gets a covisibility constraint.
TEST(VisualOdometry, CovisibilityWindowOfOneIsTheChain) {
  synthetic::TrajectoryOptions to;
  to.frames = 4;
  to.speed = 0.9;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  OdometryOptions options;
  options.keyframe_min_matches = 100000;
  options.covisibility.window_keyframes = 1;
  VisualOdometry odometry(options);
  for (const StampedPose& pose : truth)
    Process(odometry, SyntheticFrame(pose, synthetic::SensorModel::kNone, 1));
  for (const OdometryKeyframe& kf : odometry.Keyframes())
    EXPECT_TRUE(kf.covisibility_constraints.empty());
}

TEST(VisualOdometry, SetKeyframePosesMovesTheReferenceOfLaterFrames) {
  synthetic::TrajectoryOptions to;
  to.frames = 3;
  to.speed = 0.3;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  VisualOdometry odometry;
  Process(odometry, SyntheticFrame(truth[0], synthetic::SensorModel::kNone, 1));
  const Pose3 moved(Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ())),
                    Eigen::Vector3d(1, 2, 3));
  odometry.SetKeyframePoses({{0, moved}});
  EXPECT_LT((odometry.Keyframes()[0].T_world_camera.translation - moved.translation).norm(), 1e-12);
  const OdometryFrameResult r =
      Process(odometry, SyntheticFrame(truth[1], synthetic::SensorModel::kNone, 1));
  ASSERT_EQ(r.keyframe_id, 0);
  const Pose3 T_truth = truth[0].T_world_body.inverse() * truth[1].T_world_body;
  const Pose3 T_moved_current = moved.inverse() * r.T_world_camera;
  EXPECT_LT((T_moved_current.translation - T_truth.translation).norm(), 2e-3);
  EXPECT_THROW(odometry.SetKeyframePoses({{5, moved}}), InputError);
}

}  // namespace
}  // namespace cairn

namespace cairn {
namespace {

// Motion blur and depth holes on one frame of a traverse: the frame gets a pose within 1 cm and
// 0.5 degrees of the truth, or its fallback says why; never a silent wrong pose.
TEST(VisualOdometry, BlurredFrameWithDepthHolesGetsAUsablePoseOrAMarkedFallback) {
  synthetic::TrajectoryOptions to;
  to.frames = 4;
  to.speed = 0.3;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  for (const int blur_px : {9, 25}) {
    VisualOdometry odometry;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      synthetic::SimulatedFrame simulated =
          SyntheticFrame(truth[i], synthetic::SensorModel::kKinect, 50 + i);
      if (i == 2) {
        // Horizontal motion blur over blur_px pixels, and 40 % of the depth pixels lost in
        // 8x8 blocks.
        cv::Mat kernel = cv::Mat::zeros(1, blur_px, CV_32F);
        kernel.setTo(1.0f / static_cast<float>(blur_px));
        cv::filter2D(simulated.frame.image, simulated.frame.image, -1, kernel);
        cv::RNG rng(3);
        for (int v = 0; v < simulated.frame.depth.rows; v += 8)
          for (int u = 0; u < simulated.frame.depth.cols; u += 8)
            if (rng.uniform(0.0, 1.0) < 0.4)
              simulated.frame
                  .depth(cv::Rect(u, v, 8, 8) &
                         cv::Rect(0, 0, simulated.frame.depth.cols, simulated.frame.depth.rows))
                  .setTo(0.0f);
      }
      const OdometryFrameResult r = Process(odometry, simulated);
      if (i != 2) continue;
      const Pose3 T_truth = truth[0].T_world_body.inverse() * truth[i].T_world_body;
      const Pose3 error = T_truth.inverse() * r.T_world_camera;
      const bool usable = error.translation.norm() < 0.01 && error.angle() < 0.5 * M_PI / 180.0;
      EXPECT_TRUE(usable || !r.fallback_reason.empty())
          << "blur " << blur_px << " px: " << 1000 * error.translation.norm() << " mm, "
          << error.angle() * 180.0 / M_PI << " deg off, and no fallback reported";
    }
  }
}

}  // namespace
}  // namespace cairn

namespace cairn {
namespace {

// Depth captured 15 ms before or after the colour image, in the pattern of TUM's fr1/xyz, on a
// camera moving sideways at 0.3 m/s (4.5 mm between the two captures). Returns the RMS error of
// the frames' positions relative to frame 6, once the velocity comes from moved depth only: the
// first frames have no velocity (or one from depth not moved), and the constant offset this gives
// the whole trajectory (below 5 mm here) is not measured.
double OffsetDepthRelativeRms(bool compensate, double* depth_time_ms) {
  synthetic::TrajectoryOptions to;
  to.frames = 16;
  to.speed = 0.3;
  to.wobble = false;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  const Pose3 T_step = truth[0].T_world_body.inverse() * truth[1].T_world_body;  // constant
  OdometryOptions options;
  options.compensate_depth_time = compensate;
  VisualOdometry odometry(options);
  std::vector<Pose3> estimates;
  *depth_time_ms = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double offset_s = (i % 3 == 1 ? 0.015 : -0.015);
    const Pose3 T_colour_depth = ScaleMotion(T_step, 1.0 / to.fps, offset_s);
    synthetic::SimulatedFrame colour = SyntheticFrame(truth[i], synthetic::SensorModel::kNone, 1);
    const synthetic::SimulatedFrame depth =
        SyntheticFrame({truth[i].timestamp, truth[i].T_world_body * T_colour_depth},
                       synthetic::SensorModel::kNone, 1);
    colour.frame.depth = depth.frame.depth;
    colour.frame.valid = depth.frame.valid;
    colour.frame.depth_time_offset_s = offset_s;
    const OdometryFrameResult r = odometry.Process(colour.frame);
    *depth_time_ms += r.times.depth_time;
    estimates.push_back(r.T_world_camera);
  }
  double sum_squared = 0;
  constexpr std::size_t kFirst = 6;
  for (std::size_t i = kFirst + 1; i < truth.size(); ++i) {
    const Pose3 T_truth = truth[kFirst].T_world_body.inverse() * truth[i].T_world_body;
    const Pose3 T_estimate = estimates[kFirst].inverse() * estimates[i];
    sum_squared += (T_estimate.translation - T_truth.translation).squaredNorm();
  }
  return std::sqrt(sum_squared / static_cast<double>(truth.size() - kFirst - 1));
}

TEST(VisualOdometry, DepthCapturedAtAnotherInstantIsMovedToTheColourImage) {
  double time_on = 0, time_off = 0;
  const double on = OffsetDepthRelativeRms(true, &time_on);
  const double off = OffsetDepthRelativeRms(false, &time_off);
  EXPECT_LT(on, 1e-3) << "without: " << off;
  EXPECT_LT(on, 0.3 * off) << "without: " << off;
  EXPECT_GT(time_on, 0.0);  // the step ran and is timed
  EXPECT_EQ(time_off, 0.0);
}

}  // namespace
}  // namespace cairn

namespace cairn {
namespace {

// A traverse fast enough that the second frame's registration to the first falls below the
// keyframe threshold while the first frame's registration does not (the threshold set between the
// two inlier counts of a run without the chain): the new keyframe is reached through the previous
// frame, its constraint within 2 mm and 0.1 degree of the truth, with a positive definite
// information. Without the option, the weak registration itself is the constraint.
TEST(VisualOdometry, WeakKeyframeLinkGoesThroughThePreviousFrame) {
  synthetic::TrajectoryOptions to;
  to.frames = 3;
  to.speed = 3.0;  // m/s at 30 fps: 10 cm a frame
  to.wobble = false;
  const Trajectory truth = synthetic::TraverseTrajectory(6, to);
  std::vector<synthetic::SimulatedFrame> frames;
  for (const StampedPose& pose : truth)
    frames.push_back(SyntheticFrame(pose, synthetic::SensorModel::kNone, 1));

  OdometryOptions probe;
  probe.keyframe_min_matches = 0;  // both frames registered to frame 0
  VisualOdometry probing(probe);
  std::vector<int> inliers;
  for (const synthetic::SimulatedFrame& f : frames)
    inliers.push_back(probing.Process(f.frame).inliers);
  ASSERT_GT(inliers[1], inliers[2] + 20) << "the second frame's registration is not weaker";

  for (const bool via_previous : {true, false}) {
    OdometryOptions options;
    options.keyframe_min_matches = (inliers[1] + inliers[2]) / 2;
    options.weak_keyframe_link_via_previous = via_previous;
    VisualOdometry odometry(options);
    std::vector<OdometryFrameResult> out;
    for (const synthetic::SimulatedFrame& f : frames) out.push_back(odometry.Process(f.frame));
    EXPECT_FALSE(out[1].is_keyframe);
    ASSERT_TRUE(out[2].is_keyframe);
    EXPECT_EQ(out[2].registration,
              via_previous ? Registration::kPreviousFrame : Registration::kKeyframe);
    EXPECT_TRUE(out[2].fallback_reason.empty()) << out[2].fallback_reason;
    ASSERT_EQ(odometry.Keyframes().size(), 2u);
    const Constraint3& c = *odometry.Keyframes()[1].constraint_from_previous;
    const Pose3 T_truth = truth[0].T_world_body.inverse() * truth[2].T_world_body;
    EXPECT_LT((c.T_from_to.translation - T_truth.translation).norm(), 2e-3) << via_previous;
    EXPECT_LT((T_truth.inverse() * c.T_from_to).angle(), 0.1 * M_PI / 180.0) << via_previous;
    using Solver = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>;
    EXPECT_GT(Solver(c.information).eigenvalues().minCoeff(), 0.0);
  }
}

}  // namespace
}  // namespace cairn
