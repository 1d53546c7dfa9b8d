#pragma once
// The odometry over a recorded sequence, evaluated as it goes: every frame of a FrameSource
// through VisualOdometry, its pose into a trajectory, its result and (with the source's ground
// truth) its matching recall into the run's statistics. What `cairn odometry` runs.

#include <cstddef>
#include <functional>
#include <optional>

#include "cairn/evaluation/odometry_stats.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/visual_odometry.h"
#include "cairn/graph/trajectory.h"
#include "cairn/local_mapping/local_mapper.h"

namespace cairn::evaluation {

struct OdometryRunOptions {
  std::size_t max_frames = 0;  // process at most this many frames; 0: all
  // Called after each frame: frames done (1-based), frames to do (0 when the source does not
  // know), the frame's result, and the keyframes so far. For progress on a terminal.
  std::function<void(std::size_t, std::size_t, const OdometryFrameResult&, std::size_t)> progress;
  // Called after each frame with its 0-based index and result (per-frame output).
  std::function<void(std::size_t, const OdometryFrameResult&)> on_frame;
  // With it, the frames go through a LocalMapper (the covisibility graph in the backend's
  // incremental optimiser) and the trajectory is the final one on the optimised keyframes;
  // without, the odometry's own poses (each frame on its keyframe, the keyframes a chain).
  std::optional<LocalMapperOptions> local_map;
};

struct OdometryRun {
  // T_world_camera of every frame, at the frame's timestamp: with a local map, after its final
  // solve (LocalMapper::FinalTrajectory); `online_trajectory`: each frame's pose as Process
  // returned it.
  Trajectory trajectory;
  Trajectory online_trajectory;
  std::optional<LocalMapperReport> local_map;
  OdometryStats stats;
  double seconds = 0.0;  // wall time of the odometry, without the recall evaluation's
};

// Runs `odometry` over `source` until its end or options.max_frames. The recall is evaluated
// against the truth the source gives beside each frame (FrameSource::LastTruth), when it has any.
// Throws InputError when the source yields no frame.
OdometryRun RunOdometry(FrameSource& source, VisualOdometry& odometry,
                        const OdometryRunOptions& options = {});

}  // namespace cairn::evaluation
