// Recorded motions placed inside a synthetic scene: centred, fitted inside the walls, clear of
// every primitive, the recording's relative motion and gravity direction kept.
#include "cairn/datasets/synthetic/trajectory_placement.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/graph/error.h"

namespace cairn::synthetic {
namespace {

// A recorded walk 8 m long along x at 0.5 m height, 4 m away from the world origin (like
// fr2/pioneer_slam, which re-anchored ended below the floor).
Trajectory LongLowWalk() {
  Trajectory t;
  for (int i = 0; i <= 80; ++i) {
    Pose3 T = LookPose({4.0 + 0.1 * i, 4.0, 0.5}, 0.3 * std::sin(0.1 * i), 0.0);
    t.push_back({i / 30.0, T});
  }
  return t;
}

TEST(TrajectoryPlacement, FitsInsideTheWallsClearOfThePrimitivesAndKeepsTheMotion) {
  const Scene scene = GenerateRubbleScene(SceneOptions{});
  const Trajectory recorded = LongLowWalk();
  Placement placement;
  const Trajectory placed = PlaceTrajectory(recorded, scene, {}, &placement);
  ASSERT_EQ(placed.size(), recorded.size());
  // 8 m scaled into the 6 m room's free 2 m radius: 4 m long.
  EXPECT_NEAR(placement.scale, 0.5, 1e-9);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const Eigen::Vector3d& p = placed[i].T_world_body.translation;
    EXPECT_LE(std::abs(p.x()), 2.0 + 1e-9) << i;
    EXPECT_LE(std::abs(p.y()), 2.0 + 1e-9) << i;
    EXPECT_GT(p.z(), 0.25) << i;  // above the floor's clearance
    // The relative motion is the recording's, scaled; the orientation changes the same way.
    if (i == 0) continue;
    const Pose3 recorded_step = recorded[i - 1].T_world_body.inverse() * recorded[i].T_world_body;
    const Pose3 placed_step = placed[i - 1].T_world_body.inverse() * placed[i].T_world_body;
    EXPECT_NEAR((placed_step.translation - 0.5 * recorded_step.translation).norm(), 0.0, 1e-9);
    EXPECT_NEAR((recorded_step.inverse() * placed_step).angle(), 0.0, 1e-9);
  }
  // Low cameras in the central pile were raised until clear.
  EXPECT_GE(placement.mean_height_m, 0.5);
  EXPECT_NEAR(placement.mean_height_m - placement.raised_m, 0.5, 1e-9);
  EXPECT_FALSE(placement.Describe().empty());
}

TEST(TrajectoryPlacement, HeightScaleTiltAndYawAreApplied) {
  Scene empty;  // no primitives: nothing to clear
  empty.room_size = 6.0;
  Trajectory recorded;
  recorded.push_back({0.0, LookPose({10, 10, 1.0}, 0.0, 0.0)});
  recorded.push_back({0.1, LookPose({10.2, 10, 1.0}, 0.0, 0.0)});
  PlacementOptions o;
  o.height = 1.5;
  o.scale = 2.0;
  o.tilt_deg = 30.0;
  o.yaw_deg = 90.0;
  Placement placement;
  const Trajectory placed = PlaceTrajectory(recorded, empty, o, &placement);
  EXPECT_NEAR(placed[0].T_world_body.translation.z(), 1.5, 1e-9);
  // Centred: the two positions straddle the origin, 0.4 m apart along y after the 90 degree turn.
  EXPECT_NEAR((placed[1].T_world_body.translation - placed[0].T_world_body.translation -
               Eigen::Vector3d(0, 0.4, 0))
                  .norm(),
              0.0, 1e-9);
  // The optical axis (camera z) points 30 degrees further down than recorded (horizontal).
  const Eigen::Vector3d axis = placed[0].T_world_body.rotation * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::asin(-axis.z()) * 180.0 / M_PI, 30.0, 1e-9);
  EXPECT_EQ(placement.raised_m, 0.0);
}

TEST(TrajectoryPlacement, BadInputIsAClearError) {
  const Scene scene = GenerateRubbleScene(SceneOptions{});
  EXPECT_THROW(PlaceTrajectory({}, scene, {}), InputError);
  PlacementOptions wide;
  wide.wall_margin_m = 3.5;
  EXPECT_THROW(PlaceTrajectory(LongLowWalk(), scene, wide), InputError);
  PlacementOptions negative;
  negative.scale = -1;
  EXPECT_THROW(PlaceTrajectory(LongLowWalk(), scene, negative), InputError);
}

}  // namespace
}  // namespace cairn::synthetic
