#pragma once
// Cairn's DDS topic names (../shared/ARCHITECTURE.md). The "rt/" prefix is rmw_cyclonedds'
// mapping of ROS 2 topics, so ROS 2 sees them as /cairn/rgbd, /cairn/keyframes, ...

namespace cairn::dds::topics {

inline constexpr const char* kRgbd = "rt/cairn/rgbd";                       // RgbdFrame_
inline constexpr const char* kKeyframes = "rt/cairn/keyframes";             // Keyframe_
inline constexpr const char* kConstraints = "rt/cairn/constraints";         // Constraint_
inline constexpr const char* kOptimizedPoses = "rt/cairn/optimized_poses";  // OptimizedPoses_
inline constexpr const char* kStatus = "rt/cairn/status";                   // NodeStatus_

}  // namespace cairn::dds::topics
