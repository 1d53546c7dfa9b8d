#pragma once
// The odometry's keyframes as the backend's vocabulary: a pose graph and a TUM trajectory.

#include <vector>

#include "cairn/frontend/visual_odometry.h"
#include "cairn/graph/pose_graph.h"
#include "cairn/graph/trajectory.h"

namespace cairn {

// The keyframes and their odometry constraints (from the predecessor and from the covisibility
// window) as a pose graph (vertex = keyframe id, value = the
// frontend's estimate T_world_camera), the first keyframe fixed.
PoseGraph3 KeyframeGraph(const std::vector<OdometryKeyframe>& keyframes);

// The keyframes' timestamps and frontend estimates T_world_camera, in keyframe order.
Trajectory KeyframeTrajectory(const std::vector<OdometryKeyframe>& keyframes);

}  // namespace cairn
