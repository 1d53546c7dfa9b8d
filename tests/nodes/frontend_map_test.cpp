// The keyframe map (nodes/keyframe_map.h): depth sampling with colours, and the voxel grid on the
// optimised poses.

#include <gtest/gtest.h>

#include "cairn/graph/error.h"
#include "cairn/nodes/keyframe_map.h"

namespace cairn::nodes {
namespace {

Frame FlatFrame(float depth_m) {
  Frame f;
  f.camera.width = 8;
  f.camera.height = 6;
  f.camera.fx = f.camera.fy = 10;
  f.camera.cx = 3.5;
  f.camera.cy = 2.5;
  f.image = cv::Mat(6, 8, CV_8UC3, cv::Scalar(10, 20, 30));  // BGR
  f.depth = cv::Mat(6, 8, CV_32FC1, cv::Scalar(depth_m));
  f.depth.at<float>(0, 0) = 0;  // no data
  f.source = "flat";
  return f;
}

TEST(KeyframeMap, SamplesValidDepthInRangeWithRgbColours) {
  MapOptions options;
  options.pixel_stride = 2;
  const KeyframeCloud cloud = SampleKeyframeCloud(FlatFrame(1.0f), 3, 7, options);
  EXPECT_EQ(cloud.robot, 3);
  EXPECT_EQ(cloud.keyframe, 7);
  ASSERT_EQ(cloud.points.size(), 4u * 3u - 1u);  // 4 x 3 samples, (0, 0) has no depth
  for (const ColouredPoint& p : cloud.points) {
    EXPECT_FLOAT_EQ(p.position.z(), 1.0f);
    EXPECT_EQ(p.rgb[0], 30);  // red from BGR
    EXPECT_EQ(p.rgb[1], 20);
    EXPECT_EQ(p.rgb[2], 10);
  }
  // Pixel (2, 0) back-projects to x = (2 - 3.5) / 10, y = (0 - 2.5) / 10 at 1 m.
  EXPECT_FLOAT_EQ(cloud.points[0].position.x(), -0.15f);
  EXPECT_FLOAT_EQ(cloud.points[0].position.y(), -0.25f);

  options.max_depth = 0.5;  // everything beyond the range
  EXPECT_TRUE(SampleKeyframeCloud(FlatFrame(1.0f), 0, 0, options).points.empty());
  options.pixel_stride = 0;
  EXPECT_THROW(SampleKeyframeCloud(FlatFrame(1.0f), 0, 0, options), InputError);
}

TEST(KeyframeMap, VoxelGridAveragesPointsOnTheOptimisedPoses) {
  KeyframeCloud a{0, 1, {}}, b{0, 2, {}}, unplaced{0, 9, {}};
  ColouredPoint p;
  p.position = {0.011f, 0.001f, 0.001f};
  p.rgb = {100, 0, 0};
  a.points.push_back(p);
  p.position = {0.001f, 0.012f, 0.001f};  // after keyframe 2's pose: the same 2 cm voxel
  p.rgb = {200, 50, 1};
  b.points.push_back(p);
  p.position = {0.5f, 0.5f, 0.5f};
  unplaced.points.push_back(p);

  OptimizedPoses poses;
  poses.poses.push_back({0, 1, Pose3::Identity(), 1});
  poses.poses.push_back(
      {0, 2, Pose3::FromRotationVector(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.005, -0.004, 0)),
       1});
  MapReport report;
  const ColouredCloud map = BuildVoxelMap({a, b, unplaced}, poses, 0.02, &report);
  ASSERT_EQ(map.size(), 1u);
  EXPECT_NEAR(map[0].position.x(), (0.011 + 0.006) / 2, 1e-6);
  EXPECT_NEAR(map[0].position.y(), (0.001 + 0.008) / 2, 1e-6);
  EXPECT_EQ(map[0].rgb[0], 150);
  EXPECT_EQ(map[0].rgb[1], 25);
  EXPECT_EQ(map[0].rgb[2], 1);  // (0 + 1 + 1) / 2 rounded
  EXPECT_EQ(report.keyframes, 2u);
  EXPECT_EQ(report.keyframes_without_pose, 1u);
  EXPECT_EQ(report.input_points, 2u);
  EXPECT_EQ(report.voxels, 1u);
  EXPECT_THROW(BuildVoxelMap({a}, poses, 0.0), InputError);
}

}  // namespace
}  // namespace cairn::nodes
