#pragma once
// A place: what the loop-closure module keeps of one keyframe to recognise it later and to verify
// a loop to it: its faces, its keypoints with their 3D points, a sampled depth cloud, and where
// the odometry put it (for leaving out the recent past).
#include <vector>

#include <Eigen/Core>

#include "cairn/frontend/features.h"
#include "cairn/frontend/frame.h"
#include "cairn/graph/constraint.h"
#include "cairn/graph/pose.h"
#include "cairn/loop_closure/landmark_face.h"

namespace cairn {

struct Place {
  RobotId robot = 0;
  int keyframe_id = 0;              // unique per robot
  double timestamp = 0;             // seconds
  Pose3 T_world_camera;             // the odometry's estimate (same robot's frame)
  double path_length_m = 0.0;       // the robot's travelled path up to this keyframe, metres
  std::vector<LandmarkFace> faces;  // keyframe_id set to this place's
  FeatureSet features;              // keypoints (with point_camera where has_depth) + descriptors
  std::vector<Eigen::Vector3d> cloud_camera;  // sampled depth points, camera frame, metres
};

/// Every `stride`-th pixel of every `stride`-th row with valid depth, back-projected into the
/// camera frame (stride >= 1). Empty for a frame without depth.
std::vector<Eigen::Vector3d> SampleDepthCloud(const Frame& frame, int stride);

}  // namespace cairn
