#pragma once
// `cairn run` and `cairn demo`: the input made ready (the synthetic loop rendered by `cairn synth`
// into OUT/input, or a TUM folder), the pipeline (cairn/nodes/pipeline.h) run under the process's
// SIGINT / SIGTERM handling, and its summary.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "cairn/nodes/pipeline.h"

namespace cairn::cli {

// Frames of the default synthetic loop (`--source synthetic`, `cairn demo`): one lap of the
// default room in about a minute on a 2-core machine (see the README's demo section).
inline constexpr std::size_t kDefaultLoopFrames = 240;

struct PipelineArgs {
  // "synthetic": the default rubble scene (seed 1) with the `loop` trajectory, rendered by
  // `cairn synth` into OUT/input first; "tum:DIR": a TUM-layout folder (a `cairn synth` output).
  std::string source = "synthetic";
  std::string config;                   // node configuration file (node_config.h); "" = defaults
  std::optional<std::uint32_t> domain;  // overrides the configuration's domain
  std::string out = "cairn_run";
  // synthetic: frames of the loop (0 = kDefaultLoopFrames); tum: at most this many (0 = all).
  std::size_t frames = 0;
  bool quiet = false;  // no progress lines and no summary
};

// Creates args.out, prepares the input and runs the pipeline. SIGINT / SIGTERM while the nodes
// run stop them cleanly and throw InputError ("interrupted"); while the synthetic input is
// rendered they end the process as usual. Throws InputError for bad arguments.
nodes::PipelineResult RunPipelineCommand(const PipelineArgs& args);

// The short summary on standard output: frames, keyframes, ATE, RPE, time, the files.
void PrintPipelineSummary(const char* command, const nodes::PipelineResult& result);

}  // namespace cairn::cli
