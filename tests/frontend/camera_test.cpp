// The camera model against OpenCV's: projection through the distortion and its inverse.
#include "cairn/frontend/camera.h"

#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

namespace cairn {
namespace {

TEST(PinholeCamera, ProjectAppliesTheDistortionAsOpenCvDoes) {
  const PinholeCamera camera = *PinholeCamera::TumPreset("fr1");
  ASSERT_TRUE(camera.HasDistortion());
  const std::vector<cv::Point3d> points{{0.0, 0.0, 1.0}, {0.3, -0.2, 1.2}, {-0.5, 0.35, 1.1}};
  std::vector<cv::Point2d> expected;
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  const std::vector<double> d(camera.distortion.begin(), camera.distortion.end());
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d, expected);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d uv = camera.Project({points[i].x, points[i].y, points[i].z});
    EXPECT_NEAR(uv.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(uv.y(), expected[i].y, 1e-9);
  }
}

// Over the whole image of the fr1 calibration (about 3 % radial distortion at the corners), the
// backprojected point projects back to its pixel within 1e-4 px and lies on OpenCV's ray (1e-7).
TEST(PinholeCamera, BackprojectInvertsTheDistortionOverTheImage) {
  const PinholeCamera camera = *PinholeCamera::TumPreset("fr1");
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  const std::vector<double> d(camera.distortion.begin(), camera.distortion.end());
  for (double v = 0; v < camera.height; v += 47.9)
    for (double u = 0; u < camera.width; u += 63.9) {
      const Eigen::Vector3d p = camera.Backproject(u, v, 1.7);
      EXPECT_DOUBLE_EQ(p.z(), 1.7);
      const Eigen::Vector2d uv = camera.Project(p);
      EXPECT_NEAR(uv.x(), u, 1e-4) << u << ", " << v;
      EXPECT_NEAR(uv.y(), v, 1e-4) << u << ", " << v;
      std::vector<cv::Point2d> in{{u, v}}, normalised;
      // OpenCV's default stops after 5 iterations (1e-5 off at the corners); run it to the end.
      cv::undistortPoints(
          in, normalised, K, d, cv::noArray(), cv::noArray(),
          cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
      EXPECT_NEAR(p.x() / p.z(), normalised[0].x, 1e-7);
      EXPECT_NEAR(p.y() / p.z(), normalised[0].y, 1e-7);
    }
}

// The pixel-ray table gives the rays Backproject computes (float precision), at integer pixels;
// other pixels and the calibration are unchanged.
TEST(PinholeCamera, PixelRaysGiveTheComputedRays) {
  const PinholeCamera camera = *PinholeCamera::TumPreset("fr1");
  const PinholeCamera with_rays = camera.WithPixelRays();
  ASSERT_TRUE(with_rays.pixel_rays);
  EXPECT_TRUE(with_rays.SameCalibration(camera));
  EXPECT_EQ(with_rays.pixel_rays->rays.size(), 2u * 640u * 480u);
  for (const auto& [u, v] : std::vector<std::pair<double, double>>{
           {0, 0}, {639, 479}, {320, 240}, {17, 402}, {12.5, 33.25}, {-3, 5}, {700, 10}}) {
    const Eigen::Vector3d a = camera.Backproject(u, v, 2.5), b = with_rays.Backproject(u, v, 2.5);
    EXPECT_NEAR((a - b).norm(), 0.0, 2e-6) << u << ", " << v;
  }
  PinholeCamera other = camera;
  other.distortion[0] += 1e-3;
  EXPECT_FALSE(other.SameCalibration(camera));
  // A copy edited after the table was built does not read the stale table.
  PinholeCamera edited = with_rays;
  edited.width = 320;
  edited.fx = 300.0;
  PinholeCamera fresh = edited;
  fresh.pixel_rays.reset();
  EXPECT_NEAR((edited.Backproject(10, 10, 1.0) - fresh.Backproject(10, 10, 1.0)).norm(), 0.0,
              1e-12);
  EXPECT_FALSE(PinholeCamera().WithPixelRays().pixel_rays);  // no distortion, no table
}

TEST(PinholeCamera, WithoutDistortionItIsThePinhole) {
  const PinholeCamera camera;  // ros-default
  EXPECT_FALSE(camera.HasDistortion());
  const Eigen::Vector3d p = camera.Backproject(100.0, 400.0, 2.0);
  EXPECT_NEAR(p.x(), (100.0 - 319.5) / 525.0 * 2.0, 1e-12);
  EXPECT_NEAR(p.y(), (400.0 - 239.5) / 525.0 * 2.0, 1e-12);
  const Eigen::Vector2d uv = camera.Project(p);
  EXPECT_NEAR(uv.x(), 100.0, 1e-12);
  EXPECT_NEAR(uv.y(), 400.0, 1e-12);
}

}  // namespace
}  // namespace cairn
