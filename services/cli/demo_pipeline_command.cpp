// cairn demo [--out DIR] [--frames N]: the README's main command. Renders the default synthetic
// rubble scene along the `loop` trajectory (once round the room, back over the start) into
// DIR/input, runs the frontend and backend nodes over DDS on it (`cairn run`), writes the run
// folder into DIR (trajectory, pose graph, map.ply, accuracy report, summary.json) and prints a
// short summary. The pose-graph-only demo is `cairn graph-demo`.

#include <chrono>
#include <iostream>
#include <memory>

#include "cairn/evaluation/report_model.h"
#include "cli/commands.h"
#include "cli/pipeline_command.h"

namespace cairn::cli {

void AddDemoCommand(CLI::App& app) {
  auto args = std::make_shared<PipelineArgs>();
  args->out = "cairn-demo";
  auto domain = std::make_shared<std::uint32_t>(0);
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "End-to-end demo: synthetic rubble scene with a loop -> frontend and backend over DDS -> "
      "trajectory, pose graph, map.ply and accuracy report in --out");
  cmd->add_option("--out", args->out, "Output folder (created)")->capture_default_str();
  cmd->add_option("--frames", args->frames,
                  "Frames of the loop (default " + std::to_string(kDefaultLoopFrames) +
                      "; fewer for a quicker run)");
  cmd->add_option("--domain", *domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", args->quiet, "No progress and no summary");
  cmd->callback([args, domain] {
    args->source = "synthetic";
    args->domain = *domain;
    const auto start = std::chrono::steady_clock::now();
    const nodes::PipelineResult result = RunPipelineCommand(*args);
    if (args->quiet) return;
    PrintPipelineSummary("demo", result);
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "demo: " << evaluation::FormatFixed(total, 1) << " s in all; open " << result.out
              << "/report.html (accuracy report) and " << result.out << "/map.ply (map)\n";
  });
}

}  // namespace cairn::cli
