// The local mapper on synthetic sequences with exact ground truth: the covisibility constraints
// enter the optimiser, the odometry follows the optimised keyframes, and the final trajectory
// stays on the truth.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include <gtest/gtest.h>

#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/frontend/visual_odometry.h"
#include "cairn/graph/error.h"
#include "cairn/local_mapping/local_mapper.h"

namespace cairn {
namespace {

const synthetic::Scene& DefaultScene() {
  static const synthetic::Scene scene = synthetic::GenerateRubbleScene(synthetic::SceneOptions{});
  return scene;
}

Frame KinectFrame(const StampedPose& pose, std::uint64_t seed) {
  synthetic::SensorConfig sensor;
  sensor.model = synthetic::SensorModel::kKinect;
  return synthetic::SimulateFrame(DefaultScene(), PinholeCamera{}, pose.T_world_body,
                                  pose.timestamp, sensor, seed)
      .frame;
}

// Out along the traverse and back to the start, 2 cm a frame, with Kinect noise.
Trajectory OutAndBack(std::size_t frames_out) {
  synthetic::TrajectoryOptions to;
  to.frames = frames_out;
  to.speed = 0.6;
  const Trajectory out = synthetic::TraverseTrajectory(6, to);
  Trajectory truth = out;
  for (std::size_t k = 1; k < out.size(); ++k)
    truth.push_back({out.back().timestamp + static_cast<double>(k) / 30.0,
                     out[out.size() - 1 - k].T_world_body});
  return truth;
}

TEST(LocalMapper, OptimisedWindowKeepsAnOutAndBackSequenceOnTheTruth) {
  const Trajectory truth = OutAndBack(8);
  OdometryOptions options;
  options.keyframe_min_matches = 100000;  // every frame a keyframe: a window of real neighbours
  VisualOdometry odometry(options);
  LocalMapper mapper(odometry);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const OdometryFrameResult r = mapper.Process(KinectFrame(truth[i], 100 + i));
    EXPECT_TRUE(r.fallback_reason.empty()) << "frame " << i << ": " << r.fallback_reason;
  }
  const UpdateSummary final_solve = mapper.Finish();
  EXPECT_TRUE(final_solve.usable);
  EXPECT_EQ(mapper.report().updates, truth.size() - 1);
  EXPECT_EQ(mapper.report().unusable_updates, 0u);
  EXPECT_GE(mapper.report().covisibility_constraints, truth.size());
  const PoseGraph3 graph = mapper.Graph();
  EXPECT_EQ(graph.vertices.size(), truth.size());
  EXPECT_EQ(graph.constraints.size(), truth.size() - 1 + mapper.report().covisibility_constraints);

  const Trajectory estimate = mapper.FinalTrajectory();
  ASSERT_EQ(estimate.size(), truth.size());
  // In the first pose's frame (the estimate starts at the identity): each pose within 5 mm and
  // 0.3 degrees of the truth, the return to the start within 3 mm.
  const Pose3 T_first_world = truth.front().T_world_body.inverse();
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Pose3 T_truth = T_first_world * truth[i].T_world_body;
    const Pose3 error = T_truth.inverse() * estimate[i].T_world_body;
    EXPECT_LT(error.translation.norm(), 5e-3) << "frame " << i;
    EXPECT_LT(error.angle(), 0.3 * M_PI / 180.0) << "frame " << i;
  }
  EXPECT_LT(estimate.back().T_world_body.translation.norm(), 3e-3);
  // The odometry's keyframes were moved to the final solve.
  for (const auto& [id, pose] : graph.vertices)
    EXPECT_LT((odometry.Keyframes()[static_cast<std::size_t>(id)].T_world_camera.translation -
               pose.translation)
                  .norm(),
              1e-12);
}

TEST(LocalMapper, RefusesAnOdometryThatHasStarted) {
  const Trajectory truth = OutAndBack(2);
  VisualOdometry odometry;
  odometry.Process(KinectFrame(truth[0], 1));
  EXPECT_THROW(LocalMapper mapper(odometry), InputError);
}

}  // namespace
}  // namespace cairn
