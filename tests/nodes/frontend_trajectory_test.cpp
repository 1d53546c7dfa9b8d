// FrameTrajectoryOn (nodes/frontend_node.h): frames re-placed on optimised keyframe poses, and the
// correction carried over to frames whose keyframe has no optimised pose.

#include <gtest/gtest.h>

#include "cairn/nodes/frontend_node.h"

namespace cairn::nodes {
namespace {

Pose3 P(double x, double y, double yaw) {
  return Pose3::FromRotationVector(Eigen::Vector3d(0, 0, yaw), Eigen::Vector3d(x, y, 0));
}

void ExpectPoseNear(const Pose3& expected, const Pose3& actual) {
  EXPECT_LT((expected.translation - actual.translation).norm(), 1e-12);
  EXPECT_LT(expected.rotation.angularDistance(actual.rotation), 1e-12);
}

FrontendFrameRecord Record(double t, VertexId keyframe, const Pose3& T_world_keyframe_frontend,
                           const Pose3& T_keyframe_camera) {
  FrontendFrameRecord r;
  r.timestamp = t;
  r.keyframe = keyframe;
  r.T_keyframe_camera = T_keyframe_camera;
  r.T_world_camera = T_world_keyframe_frontend * T_keyframe_camera;
  return r;
}

TEST(FrameTrajectoryOn, PlacesFramesOnOptimisedKeyframesAndCarriesTheCorrection) {
  // Frontend estimates: keyframe 0 at the origin, keyframe 1 one metre ahead turned 90 degrees,
  // keyframe 2 (no optimised pose yet) further on.
  const Pose3 kf0 = Pose3::Identity(), kf1 = P(1, 0, M_PI / 2), kf2 = P(1, 1, M_PI);
  const Pose3 step = P(0.1, 0, 0.05);
  const std::vector<FrontendFrameRecord> frames = {
      Record(0.0, 0, kf0, Pose3::Identity()), Record(0.1, 0, kf0, step),
      Record(0.2, 1, kf1, Pose3::Identity()), Record(0.3, 1, kf1, step),
      Record(0.4, 2, kf2, Pose3::Identity()), Record(0.5, 2, kf2, step)};

  OptimizedPoses poses;
  poses.revision = 3;
  const Pose3 opt0 = Pose3::Identity(), opt1 = P(0.9, 0.05, M_PI / 2 + 0.02);
  poses.poses.push_back({0, 0, opt0, 3});
  poses.poses.push_back({0, 1, opt1, 3});
  poses.poses.push_back({7, 2, P(50, 50, 0), 3});  // another robot's keyframe 2: not used

  const Trajectory t = FrameTrajectoryOn(frames, 0, poses);
  ASSERT_EQ(t.size(), frames.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(t[i].timestamp, frames[i].timestamp);
  ExpectPoseNear(opt0, t[0].T_world_body);
  ExpectPoseNear(opt0 * step, t[1].T_world_body);
  ExpectPoseNear(opt1, t[2].T_world_body);
  ExpectPoseNear(opt1 * step, t[3].T_world_body);
  // Keyframe 2 has no optimised pose (for robot 0): its frames move with keyframe 1's correction
  // opt1 * kf1^-1, applied to the frontend's estimates.
  const Pose3 correction = opt1 * kf1.inverse();
  ExpectPoseNear(correction * kf2, t[4].T_world_body);
  ExpectPoseNear(correction * kf2 * step, t[5].T_world_body);
}

TEST(FrameTrajectoryOn, WithoutAnyOptimisedPoseKeepsTheFrontendEstimate) {
  const std::vector<FrontendFrameRecord> frames = {Record(1.0, 0, P(1, 2, 0.3), P(0.1, 0, 0)),
                                                   Record(2.0, 1, P(2, 2, 0.4), P(0, 0.1, 0))};
  const Trajectory t = FrameTrajectoryOn(frames, 0, OptimizedPoses{});
  ASSERT_EQ(t.size(), 2u);
  ExpectPoseNear(frames[0].T_world_camera, t[0].T_world_body);
  ExpectPoseNear(frames[1].T_world_camera, t[1].T_world_body);
  EXPECT_TRUE(FrameTrajectoryOn({}, 0, OptimizedPoses{}).empty());
}

}  // namespace
}  // namespace cairn::nodes
