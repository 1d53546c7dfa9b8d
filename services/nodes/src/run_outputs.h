#pragma once
// The run folder of the pipeline (cairn/nodes/pipeline.h lists its files), written from the
// nodes' results after the final optimisation.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cairn/evaluation/odometry_stats.h"
#include "cairn/graph/keyframe_records.h"
#include "cairn/graph/trajectory.h"
#include "cairn/nodes/frontend_node.h"
#include "cairn/nodes/pipeline.h"

namespace cairn::nodes {

struct RunOutputInputs {
  std::string out;
  const nodes::FrontendNode* frontend = nullptr;
  RobotId robot = 0;
  OptimizedPoses poses;  // after the final optimisation
  double voxel_size = 0.015;
  const evaluation::OdometryStats* stats = nullptr;
  std::string mode;             // odometry mode name
  std::string intrinsics;       // where the camera came from
  double frontend_seconds = 0;  // frontend wall time without the recall evaluation
  std::optional<Trajectory> groundtruth;
  // Extra summary.json entries (source, backend counters, ...).
  nlohmann::ordered_json summary_extra = nlohmann::ordered_json::object();
};

// Writes every file of the run folder and returns the result (seconds, input_seconds and
// acknowledged are left to the caller). Throws InputError naming a file that cannot be written.
PipelineResult WriteRunFolder(const RunOutputInputs& in, double seconds);

}  // namespace cairn::nodes
