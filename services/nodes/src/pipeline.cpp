#include "cairn/nodes/pipeline.h"

#include <chrono>
#include <exception>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cairn/backend/optimizer.h"
#include "cairn/evaluation/odometry_stats.h"
#include "cairn/evaluation/recall_observer.h"
#include "cairn/evaluation/report_model.h"
#include "cairn/frontend/tum_rgbd_source.h"
#include "cairn/graph/error.h"
#include "cairn/nodes/backend_node.h"
#include "cairn/nodes/frontend_node.h"
#include "run_outputs.h"

namespace cairn::nodes {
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
                                {"termination", ToString(solve.termination)},
                                {"iterations", solve.iterations},
                                {"initial_objective", solve.initial_objective},
                                {"final_objective", solve.final_objective}};
  if (!solve.usable) return poses;  // keep the incremental estimates
  for (OptimizedPose& p : poses.poses) {
    const std::optional<VertexId> v = service.VertexOf(p.robot, p.keyframe);
    if (v && graph.HasVertex(*v)) p.T_world_keyframe = graph.vertices.at(*v);
  }
  ++poses.revision;
  return poses;
}

}  // namespace

PipelineResult RunPipeline(const PipelineOptions& args, const std::atomic<bool>& stop) {
  const std::string& input = args.input;
  const double input_seconds = args.input_seconds;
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

  evaluation::OdometryStats stats;
  evaluation::RecallObserver recall(frontend_options.odometry);
  frontend.ObserveWithTruth(&recall);
  const std::size_t max_frames = args.max_frames;
  frontend.Run(
      source, stop,
      [&](std::size_t i, const OdometryFrameResult& r) {
        stats.Add(i, r);
        stats.AddRecall(recall.Last());
      },
      max_frames);
  const double frontend_seconds = SecondsSince(start) - stats.times().evaluation / 1000.0;
  if (stop.load()) throw InputError("interrupted");
  if (stats.frames() == 0) throw InputError(input + ": no frames");
  const bool acknowledged = frontend.WaitForAcknowledgement(kAcknowledgementTimeout);
  if (!acknowledged)
    std::cerr << "run: warning: the backend did not acknowledge every keyframe and constraint "
                 "within "
              << kAcknowledgementTimeout.count() << " s\n";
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
  out.mode = ToString(frontend_options.odometry.mode);
  out.intrinsics = source.IntrinsicsSource();
  out.frontend_seconds = frontend_seconds;
  if (source.HasGroundTruth()) {
    TumReadOptions read;
    read.duplicates = DuplicateTimestamps::kKeepLast;
    out.groundtruth =
        ReadTumTrajectory((fs::path(input) / evaluation::kRunGroundTruth).string(), read);
  }
  const GraphServiceStatus status = backend.Status();
  out.summary_extra["source"] = args.source;
  out.summary_extra["input"] = input;
  out.summary_extra["input_seconds"] = input_seconds;
  out.summary_extra["acknowledged"] = acknowledged;
  out.summary_extra["backend"] = {
      {"received", status.counters.received}, {"applied", status.counters.applied},
      {"rejected", status.counters.rejected}, {"duplicates", status.counters.duplicates},
      {"gaps", status.counters.gaps},         {"revision", status.revision},
      {"keyframes", status.keyframes},        {"constraints", status.constraints}};
  PipelineResult result = WriteRunFolder(out, SecondsSince(start));
  result.seconds = SecondsSince(start);
  result.input_seconds = input_seconds;
  result.acknowledged = acknowledged;
  return result;
}

}  // namespace cairn::nodes
