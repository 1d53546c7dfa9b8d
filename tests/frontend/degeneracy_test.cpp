// The aperture flag (seed 002 Sect. 4.2.2) end to end: a camera sliding along a flat, textureless
// wall (datasets/synthetic/textureless_wall.json) sees nothing that fixes its motion along the
// wall, and every frame says so, with the direction; a camera looking into a textureless corner
// of three planes is fixed in every direction and is not flagged.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/frontend/visual_odometry.h"

namespace cairn {
namespace {

// A camera at `position` looking along world -y (x right = world -x, y down = world -z).
Pose3 LookingAlongMinusY(const Eigen::Vector3d& position) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(-1, 0, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(0, -1, 0);
  return Pose3(Eigen::Quaterniond(R), position);
}

Frame Render(const synthetic::Scene& scene, const Pose3& T_world_camera, double timestamp) {
  synthetic::SensorConfig sensor;
  sensor.model = synthetic::SensorModel::kKinect;
  return synthetic::SimulateFrame(scene, PinholeCamera{}, T_world_camera, timestamp, sensor, 7)
      .frame;
}

TEST(Degeneracy, SlidingAlongATexturelessWallIsFlaggedWithTheDirection) {
  const synthetic::Scene wall = synthetic::ReadSceneJson(
      std::string(CAIRN_SOURCE_DIR) + "/datasets/synthetic/textureless_wall.json");
  VisualOdometry odometry;
  int flagged = 0, frames = 0;
  for (int i = 0; i < 8; ++i) {
    // 1.2 m from the wall (its face at y = -3), sliding 2 cm a frame along it.
    const Pose3 T_world_camera = LookingAlongMinusY({-0.2 + 0.02 * i, -1.8, 1.2});
    const OdometryFrameResult r = odometry.Process(Render(wall, T_world_camera, i / 30.0));
    if (i == 0) continue;
    ++frames;
    if (r.degenerate) {
      ++flagged;
      // The wall leaves the translations in its plane open (camera x and y).
      EXPECT_NE(r.degenerate_direction.find("translation"), std::string::npos)
          << "frame " << i << ": " << r.degenerate_direction;
    }
    // Distance to the wall is observed: the estimate stays 1.2 m from it (camera z = depth).
    EXPECT_NEAR(r.T_world_camera.translation.z(), 0.0, 0.02) << "frame " << i;
  }
  EXPECT_EQ(flagged, frames) << "every frame after the first leaves the wall's directions open";
}

TEST(Degeneracy, ATexturelessCornerOfThreePlanesIsNotFlagged) {
  const synthetic::Scene corner = synthetic::ParseSceneJson(R"({
    "primitives": [
      {"kind": "box", "role": "floor", "position": [0, 0, -0.05], "size": [8, 8, 0.1],
       "textureless": true},
      {"kind": "box", "role": "wall", "position": [0, -3.05, 1.25], "size": [8, 0.1, 2.5],
       "textureless": true},
      {"kind": "box", "role": "wall", "position": [-1.05, -1.5, 1.25], "size": [0.1, 3.2, 2.5],
       "textureless": true}
    ]})",
                                                            "corner");
  VisualOdometry odometry;
  Pose3 T_world_first;
  for (int i = 0; i < 6; ++i) {
    // Looking at the corner where the two walls meet the floor, moving 1 cm a frame sideways.
    Pose3 T_world_camera = LookingAlongMinusY({-0.3 + 0.01 * i, -1.6, 1.0});
    T_world_camera.rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(-0.35, Eigen::Vector3d::UnitZ())) *
        T_world_camera.rotation *
        Eigen::Quaterniond(Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitX()));  // pitched down
    if (i == 0) T_world_first = T_world_camera;
    const OdometryFrameResult r = odometry.Process(Render(corner, T_world_camera, i / 30.0));
    EXPECT_FALSE(r.degenerate) << "frame " << i << ": " << r.degenerate_direction;
    // Registered (by dSig and ICP: there are no keypoints), on the truth within 1 cm.
    EXPECT_TRUE(r.fallback_reason.empty() || r.used_dsig)
        << "frame " << i << ": " << r.fallback_reason;
    EXPECT_NE(r.registration, Registration::kConstantVelocity) << "frame " << i;
    const Pose3 T_truth = T_world_first.inverse() * T_world_camera;
    EXPECT_LT((r.T_world_camera.translation - T_truth.translation).norm(), 0.01) << "frame " << i;
  }
}

}  // namespace
}  // namespace cairn
