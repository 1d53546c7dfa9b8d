// Configuration reasoning: correspondences that agree in the rigid invariants form the largest
// consistent set, and their faces give the transform between the two views.
#include "cairn/loop_closure/face_configuration.h"

#include <cmath>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace cairn {
namespace {

LandmarkFace Face(const Eigen::Vector3d& centroid, const Eigen::Vector3d& normal) {
  LandmarkFace f;
  f.centroid_camera = centroid;
  f.normal_camera = normal.normalized();
  f.u_axis_camera = f.normal_camera.unitOrthogonal();
  f.v_axis_camera = f.normal_camera.cross(f.u_axis_camera);
  return f;
}

LandmarkFace Moved(const LandmarkFace& f, const Pose3& T) {
  LandmarkFace g = f;
  g.centroid_camera = T * f.centroid_camera;
  g.normal_camera = T.rotation * f.normal_camera;
  g.u_axis_camera = T.rotation * f.u_axis_camera;
  g.v_axis_camera = T.rotation * f.v_axis_camera;
  return g;
}

// A place with four faces (a desk, a wall, a monitor, a box side) and the query: the same faces
// seen from a camera moved by T_place_query (query point = T_place_query^-1 * place point).
struct Views {
  Place place, query;
  Pose3 T_place_query;
};

Views FourFaces() {
  Views v;
  v.T_place_query =
      Pose3::FromRotationVector(Eigen::Vector3d(0.1, -0.4, 0.05), Eigen::Vector3d(0.6, -0.1, 0.3));
  v.place.faces = {Face({0.0, 0.5, 2.0}, {0, -1, -0.2}), Face({0.3, -0.4, 3.0}, {0, 0, -1}),
                   Face({-0.6, 0.0, 2.2}, {0.3, 0, -1}), Face({0.8, 0.2, 1.8}, {-1, 0, -0.3})};
  const Pose3 T_query_place = v.T_place_query.inverse();
  for (const LandmarkFace& f : v.place.faces) v.query.faces.push_back(Moved(f, T_query_place));
  return v;
}

std::vector<FaceCorrespondence> Identity(int n) {
  std::vector<FaceCorrespondence> c;
  for (int i = 0; i < n; ++i) {
    FaceCorrespondence x;
    x.query_face = i;
    x.place_face = i;
    x.match.combined = 0.2;
    c.push_back(x);
  }
  return c;
}

TEST(FaceConfigurationTest, RigidlyMovedFacesAreConsistentAndGiveTheTransform) {
  const Views v = FourFaces();
  const FaceConfiguration c = ReasonAboutConfiguration(v.query, v.place, Identity(4));
  ASSERT_EQ(c.consistent.size(), 4U);
  ASSERT_TRUE(c.T_place_query.has_value());
  EXPECT_FALSE(c.single_face);
  const Pose3 error = v.T_place_query.inverse() * *c.T_place_query;
  EXPECT_LT(error.translation.norm(), 1e-6);
  EXPECT_LT(Eigen::AngleAxisd(error.rotation).angle(), 1e-6);
}

TEST(FaceConfigurationTest, AFaceOutOfPlaceIsLeftOut) {
  Views v = FourFaces();
  // The query's third face is 0.5 m away from where the others put it.
  v.query.faces[2].centroid_camera += Eigen::Vector3d(0.5, 0.0, 0.0);
  const FaceConfiguration c = ReasonAboutConfiguration(v.query, v.place, Identity(4));
  ASSERT_EQ(c.consistent.size(), 3U);
  for (const FaceCorrespondence& x : c.consistent) EXPECT_NE(x.query_face, 2);
  ASSERT_TRUE(c.T_place_query.has_value());
}

TEST(FaceConfigurationTest, RigidlyInconsistentSetGivesNoTransform) {
  Views v = FourFaces();
  // Every pair disagrees: the query's faces scattered (distances doubled, normals turned).
  for (std::size_t i = 0; i < v.query.faces.size(); ++i) {
    v.query.faces[i].centroid_camera *= 1.0 + 0.8 * static_cast<double>(i);
    v.query.faces[i].normal_camera =
        Eigen::AngleAxisd(0.7 * static_cast<double>(i), Eigen::Vector3d::UnitY()) *
        v.query.faces[i].normal_camera;
  }
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      EXPECT_FALSE(
          ConsistentPair(v.query.faces[i], v.place.faces[i], v.query.faces[j], v.place.faces[j]))
          << i << " " << j;
  // The set is rejected: one face survives, as a single-face hypothesis for the keypoints to
  // confirm, or, when only distinctive faces may propose alone, nothing.
  const FaceConfiguration c = ReasonAboutConfiguration(v.query, v.place, Identity(4));
  EXPECT_EQ(c.consistent.size(), 1U);
  EXPECT_TRUE(c.single_face);
  FaceConfigurationOptions strict;
  strict.single_face_max_combined = 0.1;
  const FaceConfiguration none = ReasonAboutConfiguration(v.query, v.place, Identity(4), strict);
  EXPECT_EQ(none.consistent.size(), 1U);
  EXPECT_FALSE(none.T_place_query.has_value()) << "one face, not distinctive enough";
}

TEST(FaceConfigurationTest, OneDistinctiveFaceGivesATransformUpToItsHalfTurn) {
  const Views v = FourFaces();
  std::vector<FaceCorrespondence> one = Identity(1);
  one[0].match.combined = 0.05;
  // The shape comparison's rotation: the query face's axes are the place's moved, so the place's
  // u axis is the query's u axis (rotation 0).
  one[0].match.rotation_rad = 0.0;
  const FaceConfiguration c = ReasonAboutConfiguration(v.query, v.place, one);
  ASSERT_TRUE(c.T_place_query.has_value());
  EXPECT_TRUE(c.single_face);
  const Pose3 error = v.T_place_query.inverse() * *c.T_place_query;
  EXPECT_LT(error.translation.norm(), 1e-6);
  EXPECT_LT(Eigen::AngleAxisd(error.rotation).angle(), 1e-6);
}

}  // namespace
}  // namespace cairn
