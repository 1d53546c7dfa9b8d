#include "cairn/frontend/keyframe_graph.h"

namespace cairn {

PoseGraph3 KeyframeGraph(const std::vector<OdometryKeyframe>& keyframes) {
  PoseGraph3 graph;
  for (const OdometryKeyframe& kf : keyframes) {
    graph.vertices[kf.id] = kf.T_world_camera;
    if (kf.constraint_from_previous) graph.constraints.push_back(*kf.constraint_from_previous);
    graph.constraints.insert(graph.constraints.end(), kf.covisibility_constraints.begin(),
                             kf.covisibility_constraints.end());
  }
  if (!keyframes.empty()) graph.fixed.insert(keyframes.front().id);
  return graph;
}

Trajectory KeyframeTrajectory(const std::vector<OdometryKeyframe>& keyframes) {
  Trajectory trajectory;
  trajectory.reserve(keyframes.size());
  for (const OdometryKeyframe& kf : keyframes)
    trajectory.push_back({kf.timestamp, kf.T_world_camera});
  return trajectory;
}

}  // namespace cairn
