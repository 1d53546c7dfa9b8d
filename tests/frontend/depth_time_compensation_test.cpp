// Moving a depth image to the colour image's capture time: the motion scaling and the warp against
// depth images rendered exactly from a tilted plane.

#include "cairn/frontend/depth_time_compensation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

// Depth along the optical axis of the plane n . p_world = d seen from T_world_camera, exact per
// pixel (through the camera's distortion): 0 where the ray misses it.
cv::Mat PlaneDepth(const PinholeCamera& camera, const Pose3& T_world_camera,
                   const Eigen::Vector3d& n_world, double d) {
  cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  const Eigen::Matrix3d R = T_world_camera.rotation_matrix();
  const Eigen::Vector3d& c = T_world_camera.translation;
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = camera.Backproject(u, v, 1.0);  // z = 1
      const double along = n_world.dot(R * ray);
      if (std::abs(along) < 1e-9) continue;
      const double z = (d - n_world.dot(c)) / along;
      if (z > 0) depth.at<float>(v, u) = static_cast<float>(z);
    }
  return depth;
}

// Median and share of pixels whose moved depth is within `tolerance` of the truth, over the pixels
// valid in both.
void CompareDepth(const cv::Mat& moved, const cv::Mat& truth, double* share_within_1mm,
                  int* compared) {
  int within = 0;
  *compared = 0;
  for (int v = 0; v < truth.rows; ++v)
    for (int u = 0; u < truth.cols; ++u) {
      const float a = moved.at<float>(v, u), b = truth.at<float>(v, u);
      if (!(a > 0.0f) || !(b > 0.0f)) continue;
      ++*compared;
      if (std::abs(a - b) <= 1e-3f) ++within;
    }
  *share_within_1mm = *compared > 0 ? static_cast<double>(within) / *compared : 0.0;
}

TEST(ScaleMotion, ScalesTheRotationVectorAndTheTranslation) {
  const Pose3 T = Pose3::FromRotationVector({0.0, 0.3, 0.0}, {0.06, 0.0, -0.03});
  const Pose3 half = ScaleMotion(T, 0.04, 0.02);
  EXPECT_NEAR(half.angle(), 0.15, 1e-12);
  EXPECT_NEAR((half.translation - Eigen::Vector3d(0.03, 0.0, -0.015)).norm(), 0.0, 1e-12);
  const Pose3 back = ScaleMotion(T, 0.04, -0.04);  // the motion undone
  EXPECT_NEAR((T * back).angle(), 0.0, 1e-12);
  EXPECT_NEAR(ScaleMotion(T, 0.04, 0.0).angle(), 0.0, 1e-12);
  EXPECT_THROW(ScaleMotion(T, 0.0, 0.01), InputError);
  EXPECT_THROW(ScaleMotion(T, 0.03, std::nan("")), InputError);
}

class MoveDepth : public ::testing::TestWithParam<bool> {};

// A tilted plane seen from the depth capture's pose and from the colour capture's pose 15 ms
// apart (0.3 m/s, 1 rad/s): the moved depth is the colour pose's depth within 1 mm on at least
// 97 % of the pixels both see (the rest: nearest-pixel rounding on the plane's slope).
TEST_P(MoveDepth, MatchesTheDepthRenderedAtTheColourPose) {
  PinholeCamera camera;
  if (GetParam()) camera = PinholeCamera::TumPreset("fr1")->WithPixelRays();  // with distortion
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  const Pose3 T_world_colour = Pose3::FromRotationVector({0.02, -0.01, 0.0}, {0.05, 0.0, 0.0});
  const Pose3 T_colour_depth = Pose3::FromRotationVector({0.0, 0.015, 0.004}, {0.0045, 0.001, 0.0});
  const cv::Mat depth = PlaneDepth(camera, T_world_colour * T_colour_depth, n, 1.6);
  const cv::Mat truth = PlaneDepth(camera, T_world_colour, n, 1.6);
  const cv::Mat moved = MoveDepthToColourTime(depth, cv::Mat(), camera, T_colour_depth);
  double share = 0;
  int compared = 0;
  CompareDepth(moved, truth, &share, &compared);
  EXPECT_GT(compared, 0.9 * camera.width * camera.height);
  EXPECT_GT(share, 0.97) << compared << " pixels compared";
  // Unmoved, the depth is off by more than 1 mm on most pixels: the test sees the motion.
  CompareDepth(depth, truth, &share, &compared);
  EXPECT_LT(share, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Camera, MoveDepth, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& camera_param) {
                           return camera_param.param ? "Fr1WithDistortion" : "Pinhole";
                         });

TEST(MoveDepthToColourTime, IdentityKeepsTheDepthAndUntrustedPixelsAreDropped) {
  PinholeCamera camera;
  const cv::Mat depth = PlaneDepth(camera, Pose3(), Eigen::Vector3d::UnitZ(), 2.0);
  cv::Mat valid(depth.size(), CV_8UC1, cv::Scalar(255));
  valid(cv::Rect(100, 100, 20, 20)).setTo(0);
  const cv::Mat moved = MoveDepthToColourTime(depth, valid, camera, Pose3());
  EXPECT_EQ(moved.at<float>(300, 400), depth.at<float>(300, 400));
  EXPECT_EQ(moved.at<float>(110, 110), 0.0f);  // untrusted: no data
  EXPECT_EQ(moved.at<float>(99, 99), depth.at<float>(99, 99));
}

TEST(MoveDepthToColourTime, BadInputIsAClearError) {
  PinholeCamera camera;
  const cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_THROW(MoveDepthToColourTime(cv::Mat(480, 640, CV_16UC1), cv::Mat(), camera, Pose3()),
               InputError);
  EXPECT_THROW(MoveDepthToColourTime(depth, cv::Mat(10, 10, CV_8UC1), camera, Pose3()), InputError);
  camera.width = 320;
  try {
    MoveDepthToColourTime(depth, cv::Mat(), camera, Pose3());
    FAIL() << "no error for a camera of another size";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("320x480"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cairn
