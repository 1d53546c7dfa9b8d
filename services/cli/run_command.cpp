// cairn run [--source synthetic|tum:DIR] [--config FILE] [--out DIR] [--domain N] [--frames N]:
// the frontend and backend nodes in one process over DDS, and the run folder
// (cairn/nodes/pipeline.h).

#include <memory>

#include "cli/commands.h"
#include "cli/pipeline_command.h"

namespace cairn::cli {

void AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<PipelineArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Frontend and backend nodes in one process over DDS; writes a run folder (trajectory, "
      "pose graph, map.ply, report)");
  cmd->add_option("--source", args->source,
                  "synthetic (the default rubble scene, loop trajectory, rendered into OUT/input) "
                  "or tum:DIR (a TUM-layout folder, e.g. `cairn synth` output)")
      ->capture_default_str();
  cmd->add_option("--config", args->config,
                  "Node configuration file (JSON; docs in node_config.h)");
  cmd->add_option("--out", args->out, "Run folder to write (created)")->capture_default_str();
  cmd->add_option("--domain", args->domain, "DDS domain id (overrides the configuration)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--frames", args->frames,
                  "synthetic: frames of the loop (default " + std::to_string(kDefaultLoopFrames) +
                      "); tum: at most this many (0 = all)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress and no summary");
  cmd->callback([args] {
    const nodes::PipelineResult result = RunPipelineCommand(*args);
    if (!args->quiet) PrintPipelineSummary("run", result);
  });
}

}  // namespace cairn::cli
