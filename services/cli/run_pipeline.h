#pragma once
// `cairn run` and `cairn demo`: the whole pipeline in one process, still over DDS. The frontend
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

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace cairn::cli {

// Frames of the default synthetic loop (`--source synthetic`, `cairn demo`): one lap of the
// default room in about a minute on a 2-core machine (see the README's demo section).
inline constexpr std::size_t kDefaultLoopFrames = 240;

struct PipelineArgs {
  // "synthetic": the default rubble scene (seed 1) with the `loop` trajectory, rendered by
  // `cairn synth` into OUT/input first; "tum:DIR": a TUM-layout folder (a `cairn synth` output).
  std::string source = "synthetic";
  std::string config;                  // node configuration file (node_config.h); "" = defaults
  std::optional<std::uint32_t> domain;  // overrides the configuration's domain
  std::string out = "cairn_run";
  // synthetic: frames of the loop (0 = kDefaultLoopFrames); tum: at most this many (0 = all).
  std::size_t frames = 0;
  bool quiet = false;  // no progress lines and no summary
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

// Runs the pipeline and writes the run folder args.out (created). SIGINT / SIGTERM while the
// nodes run stop them cleanly (ShutdownSignals; participants deleted) and throw InputError
// ("interrupted"); while the synthetic input is rendered they end the process as usual. Throws
// InputError for bad arguments or input, DdsError / StoreError when a node cannot start.
PipelineResult RunPipeline(const PipelineArgs& args);

// The short summary on standard output: frames, keyframes, ATE, RPE, time, the files.
void PrintPipelineSummary(const char* command, const PipelineResult& result);

}  // namespace cairn::cli
