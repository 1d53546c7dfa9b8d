// Landmark faces from rendered frames: a coloured rectangle on a plane in front of a wall, with
// the geometry known exactly.
#include "cairn/loop_closure/face_extraction.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cairn/graph/error.h"

#include "cairn/graph/pose.h"

namespace cairn {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A scene of planes seen by a 640x480 camera: each pixel takes the nearest plane whose polygon it
// sees. A plane: its pose (T_camera_plane: the plane's x, y span it, z is its normal), and a
// polygon in its x-y coordinates (metres), and a colour (BGR).
struct PlanarPatch {
  Pose3 T_camera_plane;
  std::vector<Eigen::Vector2d> polygon;
  cv::Vec3b bgr;
};

bool Inside(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

Frame Render(const std::vector<PlanarPatch>& patches) {
  Frame frame;
  frame.camera = PinholeCamera{};
  frame.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  frame.depth = cv::Mat(480, 640, CV_32F, cv::Scalar(0));
  frame.source = "rendered";
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d ray = frame.camera.Backproject(u, v, 1.0);
      double best = 1e9;
      for (const PlanarPatch& patch : patches) {
        const Eigen::Vector3d n = patch.T_camera_plane.rotation_matrix().col(2);
        const Eigen::Vector3d o = patch.T_camera_plane.translation;
        const double t = n.dot(o) / n.dot(ray);
        if (!(t > 0.0) || t >= best) continue;
        const Eigen::Vector3d q = patch.T_camera_plane.inverse() * (t * ray);
        if (!Inside(patch.polygon, q.head<2>())) continue;
        best = t;
        frame.image.at<cv::Vec3b>(v, u) = patch.bgr;
        frame.depth.at<float>(v, u) = static_cast<float>(t);
      }
    }
  return frame;
}

std::vector<Eigen::Vector2d> Rectangle(double length, double width, double angle) {
  const Eigen::Vector2d a(std::cos(angle), std::sin(angle)), b(-std::sin(angle), std::cos(angle));
  return {0.5 * (-length * a - width * b), 0.5 * (length * a - width * b),
          0.5 * (length * a + width * b), 0.5 * (-length * a + width * b)};
}

// A grey wall 3 m away filling the view, and a red 0.4 x 0.2 m rectangle on a plane 1.5 m away,
// tilted by `tilt` about the camera's x axis, the rectangle turned by `turn` in its plane.
std::vector<PlanarPatch> WallAndRectangle(double tilt, double turn) {
  PlanarPatch wall{Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 3.0)),
                   Rectangle(20, 20, 0), cv::Vec3b(128, 128, 128)};
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()));
  PlanarPatch card{Pose3(tilted, Eigen::Vector3d(0.05, -0.03, 1.5)), Rectangle(0.4, 0.2, turn),
                   cv::Vec3b(40, 40, 220)};
  return {wall, card};
}

const LandmarkFace* Reddest(const FrameFaces& faces) {
  const LandmarkFace* best = nullptr;
  for (const LandmarkFace& f : faces.faces)
    if (!best || f.mean_rgb.x() - f.mean_rgb.z() > best->mean_rgb.x() - best->mean_rgb.z())
      best = &f;
  return best;
}

double AngleDistance(double a, double b, double period) {
  const double d = std::fmod(std::abs(a - b), period);
  return std::min(d, period - d);
}

TEST(FaceExtractionTest, RectangleOnAPlaneHasItsGeometryAndColour) {
  const double tilt = 30.0 * kPi / 180.0;
  const FrameFaces faces = ExtractFaces(Render(WallAndRectangle(tilt, 0.0)));
  EXPECT_EQ(faces.report.faces, 2) << "the wall and the rectangle";
  const LandmarkFace* card = Reddest(faces);
  ASSERT_NE(card, nullptr);
  // The plane's normal towards the camera: -z turned by the tilt.
  const Eigen::Vector3d normal =
      -(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ());
  EXPECT_LT(std::acos(std::min(1.0, card->normal_camera.dot(normal))), 1.0 * kPi / 180.0);
  // Region boundaries sit inside the gradient band (a few pixels at 1.5 m, ~3 mm each): the
  // centroid within 1 cm, the extent within 3 cm, the area within 20 %.
  EXPECT_LT((card->centroid_camera - Eigen::Vector3d(0.05, -0.03, 1.5)).norm(), 0.01);
  EXPECT_NEAR(card->extent_m.x(), 0.4, 0.03);
  EXPECT_NEAR(card->extent_m.y(), 0.2, 0.03);
  EXPECT_NEAR(card->area_m2, 0.08, 0.016);
  EXPECT_NEAR(card->mean_rgb.x(), 220.0 / 255.0, 0.02);
  EXPECT_NEAR(card->mean_rgb.z(), 40.0 / 255.0, 0.02);
  EXPECT_LT(card->plane_rms_m, 1e-3);
  EXPECT_DOUBLE_EQ(card->border_fraction, 0.0);
}

TEST(FaceExtractionTest, RectangleTurnedInItsPlaneCorrelatesAtTheTurn) {
  const double tilt = 25.0 * kPi / 180.0;
  const FrameFaces reference = ExtractFaces(Render(WallAndRectangle(tilt, 0.0)));
  const LandmarkFace* a = Reddest(reference);
  ASSERT_NE(a, nullptr);
  double worst_same = 0.0;
  for (double degrees : {15.0, 40.0, 65.0, -30.0}) {
    const double turn = degrees * kPi / 180.0;
    const FrameFaces turned = ExtractFaces(Render(WallAndRectangle(tilt, turn)));
    const LandmarkFace* b = Reddest(turned);
    ASSERT_NE(b, nullptr);
    const ShapeAlignment alignment = CompareShapes(a->shape, b->shape);

    // The rectangle turns by `turn` about the plane's z axis, which points away from the camera;
    // the face's rotation is about its normal, which points towards it: -turn. A rectangle is
    // the same turned by 180 degrees.
    EXPECT_LT(AngleDistance(alignment.rotation_rad, -turn, kPi), 4.0 * kPi / 180.0) << degrees;
    EXPECT_EQ(turned.report.faces, 2) << degrees;
    // The smoothing rounds the corners into short extra edges.
    EXPECT_LT(alignment.disparity, 0.3) << degrees;
    worst_same = std::max(worst_same, alignment.disparity);
  }
}

TEST(FaceExtractionTest, OtherShapesAreFartherThanTheSameShapeTurned) {
  const double tilt = 25.0 * kPi / 180.0;
  const LandmarkFace rectangle = *Reddest(ExtractFaces(Render(WallAndRectangle(tilt, 0.0))));
  const LandmarkFace turned = *Reddest(ExtractFaces(Render(WallAndRectangle(tilt, 0.7))));
  std::vector<PlanarPatch> triangle = WallAndRectangle(tilt, 0.0);
  triangle[1].polygon = {{-0.25, -0.15}, {0.25, -0.15}, {0.0, 0.2}};
  std::vector<PlanarPatch> square = WallAndRectangle(tilt, 0.3);
  square[1].polygon = Rectangle(0.28, 0.28, 0.3);
  const double same = CompareShapes(rectangle.shape, turned.shape).disparity;
  // A triangle's orientations differ; a square has the rectangle's, in another ratio (the extent
  // tells them apart better).
  const std::pair<std::vector<PlanarPatch>, double> others[] = {{triangle, 0.1}, {square, 0.0}};
  for (const auto& [other, margin] : others) {
    const FrameFaces faces = ExtractFaces(Render(other));
    const LandmarkFace* face = Reddest(faces);
    ASSERT_NE(face, nullptr);
    EXPECT_GT(CompareShapes(rectangle.shape, face->shape).disparity, same + margin);
  }
}

TEST(FaceExtractionTest, FoldedRegionIsNotPlanarAndIsCounted) {
  // One red region over two planes meeting at 90 degrees (a box's edge seen from the front).
  const Eigen::Quaterniond left(Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond right(Eigen::AngleAxisd(-kPi / 4, Eigen::Vector3d::UnitY()));
  PlanarPatch wall{Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 3.0)),
                   Rectangle(20, 20, 0), cv::Vec3b(128, 128, 128)};
  const double h = 0.25;  // half the width of each half, metres
  PlanarPatch a{Pose3(left, Eigen::Vector3d(-h / std::sqrt(2.0), 0, 1.2 + h / std::sqrt(2.0))),
                {{-h, -0.2}, {h, -0.2}, {h, 0.2}, {-h, 0.2}},
                cv::Vec3b(40, 40, 220)};
  PlanarPatch b{Pose3(right, Eigen::Vector3d(h / std::sqrt(2.0), 0, 1.2 + h / std::sqrt(2.0))),
                {{-h, -0.2}, {h, -0.2}, {h, 0.2}, {-h, 0.2}},
                cv::Vec3b(40, 40, 220)};
  const FrameFaces faces = ExtractFaces(Render({wall, a, b}));
  EXPECT_EQ(faces.report.regions, 2);
  EXPECT_EQ(faces.report.not_planar, 1);
  EXPECT_EQ(faces.report.faces, 1) << "the wall";
  EXPECT_EQ(faces.report.regions, faces.report.faces + faces.report.not_planar +
                                      faces.report.without_depth + faces.report.oblique);
}

TEST(FaceExtractionTest, FrameWithoutDepthGivesNoFacesAndCountsItsRegions) {
  Frame frame = Render(WallAndRectangle(0.3, 0.0));
  frame.depth = cv::Mat();
  const FrameFaces faces = ExtractFaces(frame);
  EXPECT_TRUE(faces.faces.empty());
  EXPECT_EQ(faces.report.regions, 2);
  EXPECT_EQ(faces.report.without_depth, 2);
}

TEST(FaceExtractionTest, KeypointsOnTheFaceAreAttached) {
  const Frame frame = Render(WallAndRectangle(0.0, 0.0));
  FeatureSet keypoints;
  keypoints.descriptors = cv::Mat(3, 4, CV_32F);
  const Eigen::Vector2d pixels[] = {{frame.camera.Project({0.05, -0.03, 1.5})},
                                    {frame.camera.Project({0.10, 0.0, 1.5})},
                                    {frame.camera.Project({1.0, 0.5, 3.0})}};  // on the wall
  for (int k = 0; k < 3; ++k) {
    Keypoint kp;
    kp.pixel = pixels[k].cast<float>();
    kp.has_depth = true;
    kp.point_camera = frame.camera.Backproject(
        pixels[k].x(), pixels[k].y(),
        frame.depth.at<float>(static_cast<int>(std::lround(pixels[k].y())),
                              static_cast<int>(std::lround(pixels[k].x()))));
    keypoints.keypoints.push_back(kp);
    keypoints.descriptors.row(k).setTo(static_cast<float>(k));
  }
  const FrameFaces faces = ExtractFaces(frame, &keypoints);
  const LandmarkFace* card = Reddest(faces);
  ASSERT_NE(card, nullptr);
  ASSERT_EQ(card->keypoint_indices, (std::vector<int>{0, 1}));
  ASSERT_EQ(card->keypoint_descriptors.rows, 2);
  EXPECT_EQ(card->keypoint_descriptors.at<float>(1, 0), 1.0F);
  EXPECT_LT((card->keypoints_camera[0] - Eigen::Vector3d(0.05, -0.03, 1.5)).norm(), 0.01);
}

TEST(FaceExtractionTest, BadInputIsAnError) {
  Frame frame = Render(WallAndRectangle(0.0, 0.0));
  FaceExtractionOptions options;
  options.min_depth_fraction = 0.0;
  EXPECT_THROW(ExtractFaces(frame, nullptr, options), InputError);
  frame.depth = cv::Mat(10, 10, CV_32F, cv::Scalar(1));
  EXPECT_THROW(ExtractFaces(frame), InputError);
  frame = Render(WallAndRectangle(0.0, 0.0));
  frame.image.convertTo(frame.image, CV_32FC3);
  try {
    ExtractFaces(frame);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rendered"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cairn
