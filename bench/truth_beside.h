#pragma once
// The ground truth a synthetic source gives beside a frame, for the recall observer.
#include "cairn/frontend/frame.h"
#include "cairn/frontend/frame_truth.h"

namespace cairn::bench {

inline FrameTruth TruthBeside(const Frame& frame) {
  FrameTruth truth;
  truth.T_world_camera = frame.T_world_camera_truth;
  truth.depth = frame.depth_truth;
  truth.object_ids = frame.object_ids;
  truth.face_ids = frame.face_ids;
  return truth;
}

}  // namespace cairn::bench
