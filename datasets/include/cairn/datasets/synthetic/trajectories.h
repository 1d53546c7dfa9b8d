#pragma once
// Camera trajectories for synthetic sequences. Poses are T_world_camera: camera frame x right,
// y down, z forward (optical axis); world z up (scene.h).
//
// Built-in trajectories for a generated room of size S (h = S / 2), both on the corridor ring
// `wall_distance` (1.1 m) from the walls, the camera `camera_height` (1.05 m) above the floor,
// looking outwards (towards the nearest wall) and pitched down `pitch_deg` (65 deg) at the rubble
// band, so that the visible surfaces are 0.7-1.4 m away (the seed 000 working range; measured on
// the default scene: median depth 1.06-1.09 m over the 300-frame traverse, >= 95 % of the pixels
// of every frame inside 0.7-1.4 m):
//  - traverse: the seed's robot. Along the south side (y = -(h - wall_distance)), starting at
//    x = -(h - wall_distance - 0.2) and moving +x at `speed` (15 mm/s; the seed: 10-20 mm/s) at
//    `fps` (30); at the end of the side it turns back (ping-pong). The robot rocks on the rubble:
//    yaw +-2 deg, pitch +-1.5 deg, roll +-1 deg, height +-5 mm (slow sinusoids, periods 4-9 s).
//  - loop: once round the corridor ring (a rounded square, corner radius 0.7 m), starting in the
//    middle of the south side and going anticlockwise, then on for `loop_overlap` (10 %) of the
//    lap so that the end revisits the start; the lap takes `frames` frames whatever its length.
//  - a TUM ground-truth file: T_world_camera at the file's stamps, thinned so that consecutive
//    frames are at least 1/fps apart (0: keep every pose), the first `frames` (0 = all). By default
//    the motion is re-anchored (T' = T_anchor T_0^-1 T) so that its first pose is the traverse
//    start, which puts any recorded motion into the scene; anchor = false keeps the file's frame.
// Timestamps of the built-ins are start_time + i / fps, rounded to microseconds.

#include <cstddef>
#include <optional>
#include <string>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/graph/pose.h"
#include "cairn/graph/trajectory.h"

namespace cairn::synthetic {

struct TrajectoryOptions {
  std::size_t frames = 300;  // 0 (TUM files only) = all poses
  double fps = 30.0;
  double speed = 0.015;         // traverse, m/s
  double camera_height = 1.05;  // metres above the floor
  double wall_distance = 1.1;   // corridor line: metres from the walls
  double pitch_deg = 65.0;      // downwards tilt of the optical axis
  double loop_overlap = 0.1;    // fraction of the lap driven again at the end of the loop
  double start_time = 0.0;      // seconds
  bool wobble = true;           // traverse: the robot's rocking
  bool anchor = true;           // TUM files: move the first pose to the traverse start
};

// The camera pose at `position` looking along heading `yaw` (radians from +x, anticlockwise),
// tilted down by `pitch` and rolled by `roll` about the optical axis.
Pose3 LookPose(const Eigen::Vector3d& position, double yaw, double pitch, double roll = 0.0);

// Throws InputError for invalid options (fps <= 0, frames == 0, a room too small for the ring).
Trajectory TraverseTrajectory(double room_size, const TrajectoryOptions& options);
Trajectory LoopTrajectory(double room_size, const TrajectoryOptions& options);
Trajectory TumFileTrajectory(const std::string& path, double room_size,
                             const TrajectoryOptions& options);

// "traverse", "loop" or a TUM file path. room_size <= 0 means the default 6 m.
Trajectory MakeTrajectory(const std::string& spec, double room_size,
                          const TrajectoryOptions& options);

}  // namespace cairn::synthetic
