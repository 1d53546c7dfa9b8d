#include "cli/pipeline_command.h"

#include <chrono>
#include <filesystem>
#include <iostream>

#include "cairn/evaluation/report_model.h"
#include "cairn/graph/error.h"
#include "cli/shutdown_signals.h"
#include "cli/synth.h"

namespace cairn::cli {
namespace {

namespace fs = std::filesystem;
using evaluation::FormatFixed;

// The input folder: args.source's TUM folder, or the synthetic loop rendered into OUT/input.
std::string PrepareInput(const PipelineArgs& args, double* seconds) {
  const auto start = std::chrono::steady_clock::now();
  if (args.source.rfind("tum:", 0) == 0) {
    const std::string dir = args.source.substr(4);
    if (dir.empty()) throw InputError("--source tum:DIR: the folder is missing");
    return dir;
  }
  if (args.source != "synthetic")
    throw InputError("--source must be 'synthetic' or 'tum:DIR', not '" + args.source + "'");
  SynthArgs synth;
  synth.out = (fs::path(args.out) / "input").string();
  synth.trajectory = "loop";
  synth.frames = args.frames > 0 ? args.frames : kDefaultLoopFrames;
  synth.sensor = "kinect";
  synth.quiet = args.quiet;
  RunSynth(synth, false);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return synth.out;
}

}  // namespace

nodes::PipelineResult RunPipelineCommand(const PipelineArgs& args) {
  std::error_code ec;
  fs::create_directories(args.out, ec);
  if (ec) throw InputError("--out: cannot create '" + args.out + "': " + ec.message());
  nodes::PipelineOptions options;
  options.input = PrepareInput(args, &options.input_seconds);
  options.source = args.source;
  options.config = args.config;
  options.domain = args.domain;
  options.out = args.out;
  options.max_frames = args.source == "synthetic" ? 0 : args.frames;
  options.quiet = args.quiet;
  ShutdownSignals signals;  // before the nodes' participants, so a signal during start-up is seen
  return nodes::RunPipeline(options, signals.stop());
}

void PrintPipelineSummary(const char* command, const nodes::PipelineResult& r) {
  auto metric = [](const std::optional<double>& v, int decimals) {
    return v ? FormatFixed(*v, decimals) : std::string("n/a");
  };
  std::cout << command << ": " << r.frames << " frames, " << r.keyframes << " keyframes, ATE rmse "
            << metric(r.ate_rmse, 4) << " m, RPE " << metric(r.rpe_trans_rmse, 4) << " m / "
            << metric(r.rpe_rot_rmse_deg, 3) << " deg per s, " << FormatFixed(r.seconds, 1) << " s";
  if (r.input_seconds > 0) std::cout << " (+ " << FormatFixed(r.input_seconds, 1) << " s input)";
  std::cout << "\n"
            << command << ": map " << r.map_points << " points; wrote " << r.out
            << "/{trajectory.txt, keyframes.txt, graph.g2o, map.ply, stats.json, summary.json"
            << (r.ate_rmse ? ", groundtruth.txt, report.html, report.md" : "") << "}\n";
}

}  // namespace cairn::cli
