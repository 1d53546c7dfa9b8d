// The loop detector end to end on rendered views of a synthetic room: a revisit is found with the
// true relative pose; keyframes within the excluded recent past are not candidates.
#include "cairn/loop_closure/loop_detector.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/trajectories.h"

namespace cairn {
namespace {

// The default room with its textures at 30 % contrast (painted surfaces, as indoors).
const synthetic::Scene& Room() {
  static const synthetic::Scene scene = [] {
    synthetic::Scene s = synthetic::GenerateRubbleScene(synthetic::SceneOptions{});
    s.texture_contrast = 0.3;
    return s;
  }();
  return scene;
}

struct View {
  Frame frame;
  FeatureSet features;
  Pose3 T_world_camera;
};

View Render(const Pose3& T_world_camera, std::uint64_t seed) {
  synthetic::SensorConfig sensor;
  sensor.model = synthetic::SensorModel::kKinect;
  View v;
  v.T_world_camera = T_world_camera;
  v.frame =
      synthetic::SimulateFrame(Room(), PinholeCamera{}, T_world_camera, 0.0, sensor, seed).frame;
  FeatureDetector detector;
  v.features = detector.Detect(IntensityImage(v.frame), cv::Mat(), v.frame.depth,
                               v.frame.ValidMask(), v.frame.camera);
  return v;
}

// The loop trajectory's first pose and the one where it comes back past the start (frame 272
// of 300, 14 m later).
Pose3 LoopPose(std::size_t index) {
  return synthetic::LoopTrajectory(Room().room_size, synthetic::TrajectoryOptions{})[index]
      .T_world_body;
}

TEST(LoopDetectorTest, RevisitIsFoundWithTheTrueRelativePose) {
  const Pose3 first = LoopPose(0), second = LoopPose(272);
  const View a = Render(first, 1), b = Render(second, 2);
  LoopDetector detector;
  const LoopQueryReport r0 = detector.Process(0, 0, a.frame, a.features, a.T_world_camera, 0.0);
  EXPECT_TRUE(r0.loops.empty());
  EXPECT_GT(r0.faces.faces, 4);
  const LoopQueryReport r1 = detector.Process(0, 30, b.frame, b.features, b.T_world_camera, 14.0);
  ASSERT_EQ(r1.loops.size(), 1U);
  const Constraint3& loop = r1.loops.front();
  EXPECT_EQ(loop.from, 0);
  EXPECT_EQ(loop.to, 30);
  EXPECT_EQ(loop.kind, ConstraintKind::kLoop);
  const Pose3 truth = first.inverse() * second;
  const Pose3 error = truth.inverse() * loop.T_from_to;
  EXPECT_LT(error.translation.norm(), 0.02);
  EXPECT_LT(Eigen::AngleAxisd(error.rotation).angle() * 180.0 / 3.14159265358979, 1.0);
}

TEST(LoopDetectorTest, RecentKeyframesAreNotCandidates) {
  const Pose3 first = LoopPose(0);
  const View a = Render(first, 1), b = Render(LoopPose(2), 2);
  LoopDetector detector;
  detector.Process(0, 0, a.frame, a.features, a.T_world_camera, 0.0);
  // Five keyframes and 0.5 m later: inside both exclusions.
  const LoopQueryReport r = detector.Process(0, 5, b.frame, b.features, b.T_world_camera, 0.5);
  EXPECT_TRUE(r.candidates.empty());
  EXPECT_TRUE(r.loops.empty());
  // Another robot's place is never excluded as recent.
  const LoopQueryReport other = detector.Process(1, 5, b.frame, b.features, b.T_world_camera, 0.5);
  EXPECT_EQ(other.loops.size(), 1U);
}

}  // namespace
}  // namespace cairn
