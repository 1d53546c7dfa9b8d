#include "cairn/datasets/synthetic/trajectory_placement.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "cairn/graph/error.h"

namespace cairn::synthetic {
namespace {

// Whether `p_world` is within `clearance` of the primitive's solid.
bool Near(const Primitive& primitive, const Eigen::Vector3d& p_world, double clearance) {
  const Eigen::Vector3d p = primitive.T_world_primitive.inverse() * p_world;
  const Eigen::Vector3d half = 0.5 * primitive.size;
  if (primitive.kind == PrimitiveKind::kBox)
    return std::abs(p.x()) < half.x() + clearance && std::abs(p.y()) < half.y() + clearance &&
           std::abs(p.z()) < half.z() + clearance;
  return std::hypot(p.x(), p.y()) < half.x() + clearance && std::abs(p.z()) < half.z() + clearance;
}

// The first camera (index) within clearance of a primitive, or -1.
long FirstBlocked(const Trajectory& t, const Scene& scene, double clearance) {
  for (std::size_t i = 0; i < t.size(); ++i)
    for (const Primitive& primitive : scene.primitives)
      if (Near(primitive, t[i].T_world_body.translation, clearance)) return static_cast<long>(i);
  return -1;
}

}  // namespace

std::string Placement::Describe() const {
  std::ostringstream s;
  s.precision(3);
  s << "recorded motion centred (its centroid was " << recorded_centroid.x() << ", "
    << recorded_centroid.y() << ", " << recorded_centroid.z() << "), scale " << scale
    << ", mean camera height " << mean_height_m << " m";
  if (raised_m > 0) s << " (raised " << raised_m << " m to clear the scene)";
  return s.str();
}

Trajectory PlaceTrajectory(const Trajectory& recorded, const Scene& scene,
                           const PlacementOptions& o, Placement* placement) {
  if (recorded.empty()) throw InputError("trajectory placement: the trajectory has no poses");
  if (!(o.scale >= 0.0)) throw InputError("trajectory placement: scale must be >= 0");
  if (!(o.clearance_m >= 0.0)) throw InputError("trajectory placement: clearance must be >= 0");
  const double half_room = 0.5 * (scene.room_size > 0 ? scene.room_size : 6.0);
  const double free_radius = half_room - o.wall_margin_m;
  if (!(free_radius > 0.0))
    throw InputError("trajectory placement: a wall margin of " + std::to_string(o.wall_margin_m) +
                     " m leaves no room in a " + std::to_string(2 * half_room) + " m room");

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const StampedPose& p : recorded) centroid += p.T_world_body.translation;
  centroid /= static_cast<double>(recorded.size());
  double extent = 0.0;  // horizontal, about the centroid
  for (const StampedPose& p : recorded)
    extent = std::max(extent, (p.T_world_body.translation - centroid).head<2>().norm());
  const double scale =
      o.scale > 0.0 ? o.scale : (extent > free_radius ? free_radius / extent : 1.0);
  const double height = o.height.value_or(centroid.z());

  const Eigen::Quaterniond yaw(
      Eigen::AngleAxisd(o.yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  // Camera x is right: a negative rotation about it turns the optical axis (z) towards y (down).
  const Eigen::Quaterniond tilt(
      Eigen::AngleAxisd(-o.tilt_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d target(o.centre_xy.x(), o.centre_xy.y(), height);
  Trajectory placed;
  placed.reserve(recorded.size());
  for (const StampedPose& p : recorded) {
    Pose3 T;
    T.translation = target + yaw * (scale * (p.T_world_body.translation - centroid));
    T.rotation = (yaw * p.T_world_body.rotation * tilt).normalized();
    placed.push_back({p.timestamp, T});
  }
  double raised = 0.0;
  for (long blocked = FirstBlocked(placed, scene, o.clearance_m); blocked >= 0;
       blocked = FirstBlocked(placed, scene, o.clearance_m)) {
    if (height + raised + 0.05 > o.max_height_m)
      throw InputError(
          "trajectory placement: frame " + std::to_string(blocked) + " stays within " +
          std::to_string(o.clearance_m) + " m of the scene's primitives up to a mean height of " +
          std::to_string(o.max_height_m) + " m; give another centre, a smaller scale or a height");
    raised += 0.05;
    for (StampedPose& p : placed) p.T_world_body.translation.z() += 0.05;
  }
  if (placement) {
    placement->scale = scale;
    placement->mean_height_m = height + raised;
    placement->raised_m = raised;
    placement->recorded_centroid = centroid;
  }
  return placed;
}

}  // namespace cairn::synthetic
