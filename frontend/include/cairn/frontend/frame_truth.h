#pragma once
// What a simulator or a dataset knows about a frame that the sensor does not give. It travels
// beside `Frame` (FrameSource::LastTruth()), never inside it; the frontend's pipeline never reads
// it: only evaluation (recall, depth error, trajectory error) and tests do.

#include <optional>

#include <opencv2/core.hpp>

#include "cairn/graph/pose.h"

namespace cairn {

struct FrameTruth {
  // The camera's true pose in the world frame (synthetic sources; datasets with ground truth).
  std::optional<Pose3> T_world_camera;
  // Synthetic only (empty otherwise): noise-free depth along the optical axis, CV_32FC1 metres
  // (0 = nothing), and per-pixel object and face ids, CV_32SC1 (0 = background / nothing).
  cv::Mat depth;
  cv::Mat object_ids;
  cv::Mat face_ids;

  bool HasLabels() const { return !object_ids.empty(); }
};

}  // namespace cairn
