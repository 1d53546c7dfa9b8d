#pragma once
// A recorded motion (a TUM ground-truth file, world z up as the TUM motion-capture frames are) put
// inside a synthetic scene so that every frame sees it: the horizontal centroid of the positions
// moved to `centre_xy`, the positions scaled about it (by default only as much as needed to fit
// `wall_margin_m` inside the walls), turned by `yaw_deg` about the vertical, the mean camera height
// set (by default the recording's own), every camera pitched down by `tilt_deg`, and then the whole
// motion raised in 5 cm steps until no camera centre is within `clearance_m` of a primitive (a box
// of the central pile, the floor). The orientations keep the recording's gravity direction, so a
// hand-held camera stays hand-held and a robot stays level. Positions scale; timestamps do not (a
// scale below 1 slows the motion by the same factor).

#include <optional>
#include <string>

#include <Eigen/Core>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/graph/trajectory.h"

namespace cairn::synthetic {

struct PlacementOptions {
  Eigen::Vector2d centre_xy{0.0, 0.0};  // world metres, where the horizontal centroid goes
  std::optional<double> height;         // mean camera height above z = 0, m (default: recorded)
  double scale = 0.0;                   // > 0: this factor; 0: 1, or less to fit the room
  double yaw_deg = 0.0;                 // about the vertical through the centroid
  double tilt_deg = 0.0;                // extra downward pitch of every camera, degrees
  double clearance_m = 0.25;            // every camera centre at least this far from a primitive
  double wall_margin_m = 1.0;           // the scaled motion stays this far inside the walls
  double max_height_m = 2.4;            // raising stops here (the walls are 2.5 m high)
};

/// What PlaceTrajectory did, for the user to read.
struct Placement {
  double scale = 1.0;
  double mean_height_m = 0.0;  // of the placed cameras
  double raised_m = 0.0;       // added to clear the scene's primitives
  Eigen::Vector3d recorded_centroid = Eigen::Vector3d::Zero();
  std::string Describe() const;  // one line
};

/// Places `recorded` in `scene` (room_size from the scene, 6 m when unknown). Throws InputError for
/// an empty trajectory, bad options (scale < 0, clearance < 0, a margin that leaves no room) or a
/// motion that cannot be cleared below max_height_m.
Trajectory PlaceTrajectory(const Trajectory& recorded, const Scene& scene,
                           const PlacementOptions& options, Placement* placement = nullptr);

}  // namespace cairn::synthetic
