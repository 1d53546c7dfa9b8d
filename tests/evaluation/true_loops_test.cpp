// The loop evaluation's ground truth: true loops from the true poses and the depth overlap, on a
// hand-built trajectory in front of a wall.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "cairn/evaluation/loop_evaluation.h"

namespace cairn::evaluation {
namespace {

// A camera at (x, 0, 0) looking along +z at a wall z = 3 (world frame = camera frame at x = 0),
// turned by yaw about its y axis.
Frame WallFrame(double x, double yaw, Pose3* T_world_camera) {
  *T_world_camera =
      Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY())), {x, 0, 0});
  Frame f;
  f.camera = PinholeCamera{};
  f.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar(100, 100, 100));
  f.depth = cv::Mat(480, 640, CV_32F, cv::Scalar(0));
  const Pose3 T = *T_world_camera;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d ray_world = T.rotation * f.camera.Backproject(u, v, 1.0);
      const double t = (3.0 - T.translation.z()) / ray_world.z();
      if (t > 0) f.depth.at<float>(v, u) = static_cast<float>(t);  // z along the optical axis
    }
  return f;
}

TEST(TrueLoopsTest, OverlappingViewsFarApartOnThePathAreLoops) {
  // Keyframes: 0 at x = 0; 1 at x = 6 m (sees another part of the wall); 2 at x = 6 m turned;
  // 3 back at x = 0.1 m, turned by 5 degrees. Path: 0, 6, 6.5, 12.6 m.
  const double xs[] = {0.0, 6.0, 6.0, 0.1};
  const double yaws[] = {0.0, 0.0, 0.3, 0.087};
  const double path[] = {0.0, 6.0, 6.5, 12.6};
  std::vector<KeyframeTruth> keyframes;
  for (int i = 0; i < 4; ++i) {
    Pose3 T;
    const Frame f = WallFrame(xs[i], yaws[i], &T);
    keyframes.push_back(MakeKeyframeTruth(i, f, T, path[i]));
  }
  EXPECT_GT(DepthOverlap(keyframes[0], keyframes[3]), 0.8);
  EXPECT_LT(DepthOverlap(keyframes[0], keyframes[1]), 0.01);
  const std::vector<std::vector<int>> loops = TrueLoops(keyframes);
  ASSERT_EQ(loops.size(), 4U);
  EXPECT_TRUE(loops[0].empty());
  EXPECT_TRUE(loops[1].empty());
  EXPECT_TRUE(loops[2].empty()) << "overlaps keyframe 1, but only 0.5 m of path apart";
  EXPECT_EQ(loops[3], (std::vector<int>{0}));
  // Closer on the path than min_path_m: not a loop even with full overlap.
  TrueLoopOptions strict;
  strict.min_path_m = 13.0;
  EXPECT_TRUE(TrueLoops(keyframes, strict)[3].empty());
}

}  // namespace
}  // namespace cairn::evaluation
