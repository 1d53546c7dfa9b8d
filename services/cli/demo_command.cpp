// cairn graph-demo: pose-graph optimisation on built-in data (the end-to-end `cairn demo` is
// demo_pipeline_command.cpp). Until the sensor pipeline landed this was `cairn demo`: it
// generates a synthetic pose graph with ground truth, optimises it and reports the accuracy:
//   DIR/input.g2o      noisy graph (dead-reckoned initial values)
//   DIR/truth.g2o      the same edges with exact measurements and true poses
//   DIR/optimized.g2o  the optimised graph
//   DIR/{initial,optimized,truth}.txt   the vertex trajectories in TUM format (stamp = id * 0.1 s)
//   DIR/trajectory.svg the optimised (and dead-reckoned) trajectory over the truth, top view
//   DIR/summary.json   the numbers printed at the end

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cairn/backend/optimizer.h"
#include "cairn/datasets/synthetic_graph.h"
#include "cairn/evaluation/trajectory_metrics.h"
#include "cairn/evaluation/trajectory_plots.h"
#include "cairn/graph/checked_output_file.h"
#include "cairn/graph/error.h"
#include "cairn/graph/g2o_io.h"
#include "cairn/graph/trajectory.h"
#include "cli/commands.h"
#include "cli/terminal.h"

namespace cairn::cli {
namespace {

using evaluation::AteResult;
using evaluation::ComputeAte;
using evaluation::ComputeRpe;
using evaluation::RpeOptions;
using evaluation::RpeResult;
using evaluation::WriteAtePlot;

struct DemoArgs {
  std::string out = "cairn-graph-demo";
  std::string kind = "sphere";
  std::size_t poses = 2500;
  std::uint64_t seed = 1;
  int threads = 1;
};

constexpr double kSecondsPerVertex = 0.1;

template <class PoseT>
Trajectory ToTrajectory(const BasicPoseGraph<PoseT>& graph) {
  Trajectory t;
  t.reserve(graph.vertices.size());
  for (const auto& [id, pose] : graph.vertices) {
    if constexpr (std::is_same_v<PoseT, Pose2>) {
      t.push_back({kSecondsPerVertex * static_cast<double>(id), pose.ToPose3()});
    } else {
      t.push_back({kSecondsPerVertex * static_cast<double>(id), pose});
    }
  }
  return t;
}

Trajectory ToTrajectory(const AnyPoseGraph& graph) {
  return std::visit([](const auto& g) { return ToTrajectory(g); }, graph);
}

void RunDemo(const DemoArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(args.out, ec);
  if (ec) throw InputError("--out: cannot create " + args.out + ": " + ec.message());
  const fs::path dir(args.out);

  SyntheticGraphOptions sim;
  sim.kind = *SyntheticKindFromString(args.kind);  // --kind: IsMember
  sim.poses = args.poses;
  sim.seed = args.seed;
  std::cout << "cairn demo: simulating a " << args.kind << " pose graph of " << args.poses
            << " poses (noise " << sim.noise_translation << " m, " << sim.noise_rotation
            << " rad per edge, seed " << args.seed << ")\n";
  SyntheticGraph graphs = GenerateSyntheticGraph(sim);
  WriteG2o((dir / "input.g2o").string(), graphs.noisy);
  WriteG2o((dir / "truth.g2o").string(), graphs.truth);
  const Trajectory initial = ToTrajectory(graphs.noisy);
  const Trajectory truth = ToTrajectory(graphs.truth);

  OptimizerOptions options;
  options.num_threads = args.threads;
  if (StderrIsTerminal()) {
    options.on_iteration = [](const IterationReport& r) {
      char line[128];
      std::snprintf(line, sizeof(line), "  iteration %2d  objective %.8g  %.2f s", r.iteration,
                    r.objective, r.seconds);
      ProgressLine(line);
    };
  }
  AnyPoseGraph optimized = graphs.noisy;
  const OptimizationSummary summary = Optimize(optimized, options);
  EndProgress();
  WriteG2o((dir / "optimized.g2o").string(), optimized);
  const Trajectory estimate = ToTrajectory(optimized);
  WriteTumTrajectory((dir / "initial.txt").string(), initial);
  WriteTumTrajectory((dir / "optimized.txt").string(), estimate);
  WriteTumTrajectory((dir / "truth.txt").string(), truth);

  const AteResult ate = ComputeAte(truth, estimate);
  const AteResult ate_initial = ComputeAte(truth, initial);
  RpeOptions rpe_options;
  rpe_options.unit = RpeOptions::Unit::kFrames;  // per edge: 1 vertex apart
  rpe_options.delta = 1.0;
  const RpeResult rpe = ComputeRpe(truth, estimate, rpe_options);
  WriteAtePlot(truth, estimate, ate, 1.0, "optimised " + args.kind + " graph vs ground truth",
               (dir / "trajectory.svg").string());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json j;
  j["kind"] = args.kind;
  j["frames"] = summary.poses;
  j["keyframes"] = summary.poses;
  j["edges"] = summary.edges;
  j["objective_kind"] = ToString(summary.objective_kind);
  j["initial_objective"] = summary.initial_objective;
  j["objective"] = summary.final_objective;
  j["iterations"] = summary.iterations;
  j["termination"] = ToString(summary.termination);
  j["ate_rmse"] = ate.error.rmse;
  j["ate_rmse_dead_reckoning"] = ate_initial.error.rmse;
  j["rpe_trans_rmse"] = rpe.translation.rmse;
  j["rpe_rot_rmse_deg"] = rpe.rotation_deg.rmse;
  j["init_seconds"] = summary.init_seconds;
  j["solve_seconds"] = summary.solve_seconds;
  j["seconds"] = seconds;
  CheckedOutputFile summary_file((dir / "summary.json").string());
  summary_file.stream() << j.dump(2) << "\n";
  summary_file.Close();

  std::printf("  %s\n", summary.BriefReport().c_str());
  std::printf("  ATE RMSE: %.4f m optimised, %.4f m dead reckoning (%zu poses)\n", ate.error.rmse,
              ate_initial.error.rmse, ate.error.count);
  std::printf("  RPE per edge: %.4f m, %.3f deg RMSE\n", rpe.translation.rmse,
              rpe.rotation_deg.rmse);
  std::printf(
      "  %.2f s in all. Files in %s/: input.g2o truth.g2o optimized.g2o optimized.txt "
      "truth.txt trajectory.svg summary.json\n",
      seconds, args.out.c_str());
}

}  // namespace

void AddGraphDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "graph-demo",
      "Cairn's main job on built-in data: simulate a pose graph, optimise it, report accuracy");
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->add_option("--kind", args->kind, "Simulated graph: sphere, grid or manhattan")
      ->check(CLI::IsMember({"sphere", "grid", "manhattan"}))
      ->capture_default_str();
  cmd->add_option("--poses", args->poses, "Number of poses")
      ->check(CLI::Range(std::size_t{2}, std::size_t{5'000'000}))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Random seed")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Solver threads")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([args] { RunDemo(*args); });
}

}  // namespace cairn::cli
