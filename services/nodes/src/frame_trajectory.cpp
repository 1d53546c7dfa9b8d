// FrameTrajectoryOn (frontend_node.h): every frame's pose on the optimised keyframe poses.

#include <map>
#include <optional>

#include "cairn/nodes/frontend_node.h"

namespace cairn::nodes {

Trajectory FrameTrajectoryOn(const std::vector<FrontendFrameRecord>& frames, RobotId robot,
                             const OptimizedPoses& poses) {
  std::map<VertexId, Pose3> optimised;
  for (const OptimizedPose& p : poses.poses)
    if (p.robot == robot) optimised[p.keyframe] = p.T_world_keyframe;

  Trajectory trajectory;
  trajectory.reserve(frames.size());
  // T_world_optimised_world_frontend of the latest keyframe seen with an optimised pose: carries
  // the frames of keyframes the backend has not placed (yet) with the graph's last correction.
  Pose3 correction = Pose3::Identity();
  for (const FrontendFrameRecord& frame : frames) {
    const auto it = optimised.find(frame.keyframe);
    Pose3 T_world_camera;
    if (it != optimised.end()) {
      T_world_camera = it->second * frame.T_keyframe_camera;
      const Pose3 T_world_keyframe_frontend =
          frame.T_world_camera * frame.T_keyframe_camera.inverse();
      correction = it->second * T_world_keyframe_frontend.inverse();
    } else {
      T_world_camera = correction * frame.T_world_camera;
    }
    T_world_camera.rotation.normalize();
    trajectory.push_back({frame.timestamp, T_world_camera});
  }
  return trajectory;
}

}  // namespace cairn::nodes
