#pragma once
// The whole pipeline in one process, still over DDS (`cairn run`, `cairn demo`). The frontend
// node (services/nodes/frontend_node.h) runs on the calling thread, the backend node
// (backend_node.h) on its own; at the end the frontend waits for the backend's acknowledgement of
// everything it published, one final full optimisation runs over the backend's graph, and the run
// folder (docs/run_folder.md) is written:
//
//   trajectory.txt   every frame, on the optimised keyframe poses (FrameTrajectoryOn)
//   keyframes.txt    the optimised keyframe poses
//   groundtruth.txt  the sequence's ground truth, when it has one
//   graph.g2o        the keyframe pose graph at the optimised poses
//   map.ply          the coloured point cloud of the map (keyframe_map.h, voxel-downsampled)
//   stats.json       the frontend statistics (as `cairn odometry --stats-json`)
//   summary.json     frames, keyframes, ate_rmse, rpe_trans_rmse, rpe_rot_rmse_deg, seconds, ...
//   report.html, report.md   the accuracy report (`cairn report`), when there is ground truth

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace cairn::nodes {

struct PipelineOptions {
  std::string input;   // the TUM-layout folder the frontend reads (e.g. a `cairn synth` output)
  std::string source;  // how the input was chosen, for summary.json (e.g. "synthetic", "tum:DIR")
  double input_seconds = 0;             // time spent making the input, for summary.json
  std::string config;                   // node configuration file (node_config.h); "" = defaults
  std::optional<std::uint32_t> domain;  // overrides the configuration's domain
  std::string out = "cairn_run";        // the run folder (must exist)
  std::size_t max_frames = 0;           // at most this many frames of the input (0 = all)
  bool quiet = false;                   // no progress lines
};

struct PipelineResult {
  std::string out;
  std::size_t frames = 0;
  std::size_t keyframes = 0;
  std::optional<double> ate_rmse;        // m; without ground truth: none
  std::optional<double> rpe_trans_rmse;  // m per RPE delta (1 s)
  std::optional<double> rpe_rot_rmse_deg;
  double seconds = 0;        // the pipeline, rendering of the input excluded
  double input_seconds = 0;  // rendering the synthetic input (0 for tum:)
  std::size_t map_points = 0;
  bool acknowledged = false;  // the backend acknowledged everything before the end
};

// Runs the pipeline on options.input and writes the run folder options.out (seconds,
// input_seconds and acknowledged filled in). `stop` set while the nodes run (e.g. by a signal
// handler in the program) stops them cleanly (participants deleted) and throws InputError
// ("interrupted"). Throws InputError for bad arguments or input, DdsError / StoreError when a
// node cannot start.
PipelineResult RunPipeline(const PipelineOptions& options, const std::atomic<bool>& stop);

}  // namespace cairn::nodes
