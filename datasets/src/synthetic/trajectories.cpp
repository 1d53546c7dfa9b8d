// Synthetic camera trajectories (synthetic/trajectories.h).

#include "cairn/datasets/synthetic/trajectories.h"

#include <cmath>
#include <fstream>

#include <Eigen/Geometry>

#include "cairn/graph/error.h"

namespace cairn::synthetic {
namespace {

double Deg(double d) { return d * M_PI / 180.0; }

void Check(double room_size, const TrajectoryOptions& o, bool need_frames) {
  if (!(o.fps > 0) || !std::isfinite(o.fps)) throw InputError("trajectory: fps must be positive");
  if (need_frames && o.frames == 0) throw InputError("trajectory: frames must be at least 1");
  if (!(o.speed >= 0) || !std::isfinite(o.speed))
    throw InputError("trajectory: speed must be >= 0");
  if (!(o.loop_overlap >= 0) || o.loop_overlap > 1)
    throw InputError("trajectory: loop_overlap must be in [0, 1]");
  if (room_size / 2 - o.wall_distance < 0.5)
    throw InputError("trajectory: the room (" + std::to_string(room_size) +
                     " m) is too small for a corridor " + std::to_string(o.wall_distance) +
                     " m from the walls");
}

double Stamp(const TrajectoryOptions& o, std::size_t i) {
  return o.start_time + std::round(static_cast<double>(i) * 1e6 / o.fps) / 1e6;
}

double Room(double room_size) { return room_size > 0 ? room_size : 6.0; }

}  // namespace

Pose3 LookPose(const Eigen::Vector3d& position, double yaw, double pitch, double roll) {
  const Eigen::Vector3d z(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                          -std::sin(pitch));
  const Eigen::Vector3d x0(std::sin(yaw), -std::cos(yaw), 0.0);
  const Eigen::Vector3d y0 = z.cross(x0);
  // Roll about the optical axis.
  const Eigen::Vector3d x = std::cos(roll) * x0 + std::sin(roll) * y0;
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return Pose3(Eigen::Quaterniond(R).normalized(), position);
}

Trajectory TraverseTrajectory(double room_size, const TrajectoryOptions& o) {
  room_size = Room(room_size);
  Check(room_size, o, true);
  const double h = room_size / 2;
  const double a = h - o.wall_distance;
  const double x_min = -(a - 0.2), x_max = a - 0.2;
  const double length = x_max - x_min;
  Trajectory out;
  out.reserve(o.frames);
  for (std::size_t i = 0; i < o.frames; ++i) {
    const double t = Stamp(o, i);
    const double tt = t - o.start_time;
    double s = std::fmod(o.speed * tt, 2 * length);
    const double x = x_min + (s < length ? s : 2 * length - s);
    double yaw = -M_PI / 2, pitch = Deg(o.pitch_deg), roll = 0, z = o.camera_height;
    if (o.wobble) {
      yaw += Deg(2.0) * std::sin(2 * M_PI * tt / 9.0);
      pitch += Deg(1.5) * std::sin(2 * M_PI * tt / 6.5 + 1.0);
      roll += Deg(1.0) * std::sin(2 * M_PI * tt / 7.7 + 2.0);
      z += 0.005 * std::sin(2 * M_PI * tt / 4.3);
    }
    out.push_back({t, LookPose({x, -a, z}, yaw, pitch, roll)});
  }
  return out;
}

Trajectory LoopTrajectory(double room_size, const TrajectoryOptions& o) {
  room_size = Room(room_size);
  Check(room_size, o, true);
  const double a = room_size / 2 - o.wall_distance;
  const double rc = std::min(0.7, 0.5 * a);
  const double hs = a - rc;  // half of a side's straight part
  const double arc = 0.5 * M_PI * rc;
  const double side = 2 * hs + arc;
  const double perimeter = 4 * side;
  const double total = perimeter * (1.0 + o.loop_overlap);
  Trajectory out;
  out.reserve(o.frames);
  for (std::size_t i = 0; i < o.frames; ++i) {
    const double s = total * static_cast<double>(i) / static_cast<double>(o.frames) +
                     hs;  // from the side's start
    const double sm = std::fmod(s, perimeter);
    const int k = std::min(3, static_cast<int>(sm / side));
    const double r = sm - k * side;
    const double phi_k = -M_PI / 2 + k * M_PI / 2;  // outward normal of side k
    const Eigen::Vector2d n(std::cos(phi_k), std::sin(phi_k)),
        tan(-std::sin(phi_k), std::cos(phi_k));
    Eigen::Vector2d p;
    double phi = phi_k;
    if (r < 2 * hs) {
      p = a * n + (r - hs) * tan;
    } else {
      const double beta = (r - 2 * hs) / rc;
      const Eigen::Vector2d c = (a - rc) * n + hs * tan;
      phi = phi_k + beta;
      p = c + rc * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    }
    out.push_back({Stamp(o, i), LookPose({p.x(), p.y(), o.camera_height}, phi, Deg(o.pitch_deg))});
  }
  return out;
}

Trajectory TumFileTrajectory(const std::string& path, double room_size,
                             const TrajectoryOptions& o) {
  if (!(o.fps >= 0) || !std::isfinite(o.fps)) throw InputError("trajectory: fps must be >= 0");
  TumReadOptions read;
  read.duplicates = DuplicateTimestamps::kKeepFirst;
  const Trajectory all = ReadTumTrajectory(path, read);
  const double min_interval = o.fps > 0 ? 1.0 / o.fps - 1e-6 : 0.0;
  Trajectory out;
  for (const StampedPose& p : all) {
    if (!out.empty() && p.timestamp - out.back().timestamp < min_interval) continue;
    out.push_back(p);
    if (o.frames > 0 && out.size() >= o.frames) break;
  }
  if (o.anchor && !out.empty()) {
    TrajectoryOptions start = o;
    start.frames = 1;
    start.fps = o.fps > 0 ? o.fps : 30.0;
    const Pose3 anchor = TraverseTrajectory(Room(room_size), start).front().T_world_body;
    const Pose3 correction = anchor * out.front().T_world_body.inverse();
    for (StampedPose& p : out) {
      p.T_world_body = correction * p.T_world_body;
      p.T_world_body.rotation.normalize();
    }
  }
  return out;
}

Trajectory MakeTrajectory(const std::string& spec, double room_size,
                          const TrajectoryOptions& options) {
  if (spec == "traverse") return TraverseTrajectory(room_size, options);
  if (spec == "loop") return LoopTrajectory(room_size, options);
  std::ifstream probe(spec);
  if (!probe)
    throw InputError("--trajectory: '" + spec +
                     "' is neither loop, traverse nor a readable TUM trajectory file");
  return TumFileTrajectory(spec, room_size, options);
}

}  // namespace cairn::synthetic
