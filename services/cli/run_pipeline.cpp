#include "cli/run_pipeline.h"

#include <chrono>
#include <exception>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cairn/backend/optimizer.h"
#include "cairn/frontend/tum_rgbd_source.h"
#include "cairn/graph/error.h"
#include "cairn/nodes/backend_node.h"
#include "cairn/nodes/frontend_node.h"
#include "cli/report_model.h"
#include "cli/run_outputs.h"
#include "cli/shutdown_signals.h"
#include "cli/synth.h"

namespace cairn::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// How long the end of a run waits for the backend to acknowledge what the frontend published.
constexpr std::chrono::seconds kAcknowledgementTimeout{60};

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The backend's poses after one full batch optimisation of its graph, started from its current
// estimates (the "final full update" of a run).
OptimizedPoses FinalPoses(const nodes::BackendNode& backend, nlohmann::ordered_json* summary) {
  const GraphService& service = backend.service();
  OptimizedPoses poses = backend.Poses();
  PoseGraph3 graph = service.Graph();
  if (graph.vertices.empty()) throw InputError("run: no keyframe reached the backend");
  OptimizerOptions options;
  options.initialization = Initialization::kNone;
  const OptimizationSummary solve = Optimize(graph, options);
  (*summary)["final_update"] = {{"usable", solve.usable},
                                {"termination", solve.termination},
                                {"iterations", solve.iterations},
                                {"initial_objective", solve.initial_objective},
                                {"final_objective", solve.final_objective}};
  if (!solve.usable) return poses;  // keep the incremental estimates
  for (OptimizedPose& p : poses.poses) {
    const std::optional<VertexId> v = service.VertexOf(p.robot, p.keyframe);
    if (v && graph.hasVertex(*v)) p.T_world_keyframe = graph.vertices.at(*v);
  }
  ++poses.revision;
  return poses;
}

// The input folder: args.source's TUM folder, or the synthetic loop rendered into OUT/input.
std::string PrepareInput(const PipelineArgs& args, double* seconds) {
  const auto start = Clock::now();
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
  *seconds = SecondsSince(start);
  return synth.out;
}

}  // namespace

PipelineResult RunPipeline(const PipelineArgs& args) {
  std::error_code ec;
  fs::create_directories(args.out, ec);
  if (ec) throw InputError("--out: cannot create '" + args.out + "': " + ec.message());
  double input_seconds = 0;
  const std::string input = PrepareInput(args, &input_seconds);

  nodes::FrontendNodeOptions frontend_options;
  nodes::BackendNodeOptions backend_options;
  if (!args.config.empty()) {
    frontend_options = nodes::ReadFrontendNodeOptions(args.config);
    backend_options = nodes::ReadBackendNodeOptions(args.config);
  }
  if (args.domain) frontend_options.node.domain = backend_options.node.domain = *args.domain;
  frontend_options.progress = frontend_options.progress && !args.quiet;

  const auto start = Clock::now();
  TumRgbdSource source(input);
  ShutdownSignals signals;  // before the participants, so a signal during start-up is seen
  const std::atomic<bool>& stop = signals.stop();
  nodes::BackendNode backend(backend_options);
  nodes::FrontendNode frontend(frontend_options);

  std::atomic<bool> backend_stop{false};
  std::exception_ptr backend_error;
  std::thread backend_thread([&] {
    try {
      backend.Run(backend_stop);
    } catch (...) {
      backend_error = std::current_exception();
    }
  });
  // Whatever happens on this thread, the backend thread is stopped and joined before the nodes
  // (and their participants) are destroyed.
  struct Joiner {
    std::atomic<bool>& stop;
    nodes::BackendNode& node;
    std::thread& thread;
    ~Joiner() {
      stop.store(true);
      node.Wake();
      if (thread.joinable()) thread.join();
    }
  } joiner{backend_stop, backend, backend_thread};

  OdometryStats stats;
  const std::size_t max_frames = args.source == "synthetic" ? 0 : args.frames;
  frontend.Run(
      source, stop, [&](std::size_t i, const OdometryFrameResult& r) { stats.Add(i, r); },
      max_frames);
  const double frontend_seconds = SecondsSince(start) - stats.times().evaluation / 1000.0;
  if (stop.load()) throw InputError("interrupted");
  if (stats.frames() == 0) throw InputError(input + ": no frames");
  const bool acknowledged = frontend.WaitForAcknowledgement(kAcknowledgementTimeout);
  if (!acknowledged)
    std::cerr << "run: warning: the backend did not acknowledge every keyframe and constraint "
                 "within " << kAcknowledgementTimeout.count() << " s\n";
  backend_stop.store(true);
  backend.Wake();
  backend_thread.join();
  if (backend_error) std::rethrow_exception(backend_error);

  RunOutputInputs out;
  out.out = args.out;
  out.frontend = &frontend;
  out.robot = frontend_options.node.robot;
  out.poses = FinalPoses(backend, &out.summary_extra);
  out.voxel_size = frontend_options.map.voxel_size;
  out.stats = &stats;
  out.mode = OdometryModeName(frontend_options.odometry.mode);
  out.intrinsics = source.IntrinsicsSource();
  out.frontend_seconds = frontend_seconds;
  if (source.HasGroundTruth()) {
    TumReadOptions read;
    read.duplicates = DuplicateTimestamps::kKeepLast;
    out.groundtruth = ReadTumTrajectory((fs::path(input) / kRunGroundTruth).string(), read);
  }
  const GraphServiceStatus status = backend.Status();
  out.summary_extra["source"] = args.source;
  out.summary_extra["input"] = input;
  out.summary_extra["input_seconds"] = input_seconds;
  out.summary_extra["acknowledged"] = acknowledged;
  out.summary_extra["backend"] = {{"received", status.counters.received},
                                  {"applied", status.counters.applied},
                                  {"rejected", status.counters.rejected},
                                  {"duplicates", status.counters.duplicates},
                                  {"gaps", status.counters.gaps},
                                  {"revision", status.revision},
                                  {"keyframes", status.keyframes},
                                  {"constraints", status.constraints}};
  PipelineResult result = WriteRunFolder(out, SecondsSince(start));
  result.seconds = SecondsSince(start);
  result.input_seconds = input_seconds;
  result.acknowledged = acknowledged;
  return result;
}

void PrintPipelineSummary(const char* command, const PipelineResult& r) {
  auto metric = [](const std::optional<double>& v, int decimals) {
    return v ? FormatFixed(*v, decimals) : std::string("n/a");
  };
  std::cout << command << ": " << r.frames << " frames, " << r.keyframes << " keyframes, ATE rmse "
            << metric(r.ate_rmse, 4) << " m, RPE " << metric(r.rpe_trans_rmse, 4) << " m / "
            << metric(r.rpe_rot_rmse_deg, 3) << " deg per s, " << FormatFixed(r.seconds, 1)
            << " s";
  if (r.input_seconds > 0) std::cout << " (+ " << FormatFixed(r.input_seconds, 1) << " s input)";
  std::cout << "\n"
            << command << ": map " << r.map_points << " points; wrote " << r.out
            << "/{trajectory.txt, keyframes.txt, graph.g2o, map.ply, stats.json, summary.json"
            << (r.ate_rmse ? ", groundtruth.txt, report.html, report.md" : "") << "}\n";
}

}  // namespace cairn::cli
