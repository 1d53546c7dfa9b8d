// cairn optimize IN.g2o -o OUT.g2o: batch pose-graph optimisation of a g2o file.

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "cairn/backend/optimizer.h"
#include "cairn/graph/error.h"
#include "cairn/graph/g2o_io.h"
#include "cli/commands.h"
#include "cli/terminal.h"

namespace cairn::cli {
namespace {

struct OptimizeArgs {
  std::string input;
  std::string output;
  std::string objective = "default";
  std::string init = "chordal";
  std::string solver = "auto";
  int max_iterations = OptimizerOptions{}.max_iterations;
  int threads = 1;
  std::optional<double> function_tolerance;
  std::string stats_json;
  std::string odometry_loss = "none";
  std::string loop_loss = "none";
  bool skip_unknown_tags = false;
  std::string indefinite = "auto";
  bool quiet = false;
  bool verbose = false;
};

RobustLoss ParseLoss(const std::string& text, const std::string& option) {
  const auto loss = RobustLossFromString(text);
  if (!loss)
    throw InputError(option + ": '" + text +
                     "' is not a loss (use none, huber[:SCALE] or cauchy[:SCALE], SCALE > 0)");
  return *loss;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void RunOptimize(const OptimizeArgs& args) {
  OptimizerOptions options;
  options.objective = *ObjectiveKindFromString(args.objective);
  options.initialization = *InitializationFromString(args.init);
  options.solver = *SolverEngineFromString(args.solver);
  options.max_iterations = args.max_iterations;
  options.num_threads = args.threads;
  options.function_tolerance = args.function_tolerance;
  options.loss_by_kind[static_cast<int>(ConstraintKind::kOdometry)] =
      ParseLoss(args.odometry_loss, "--odometry-loss");
  options.loss_by_kind[static_cast<int>(ConstraintKind::kLoop)] =
      ParseLoss(args.loop_loss, "--loop-loss");
  const bool progress = !args.quiet && StderrIsTerminal();
  if (progress) {
    options.on_iteration = [](const IterationReport& r) {
      char line[160];
      std::snprintf(line, sizeof(line), "iteration %3d  objective %.10g  |gradient| %.3e  %.3f s",
                    r.iteration, r.objective, r.gradient_max_norm, r.seconds);
      ProgressLine(line);
    };
  }

  const auto read_start = std::chrono::steady_clock::now();
  G2oReadOptions read_options;
  read_options.skip_unknown_tags = args.skip_unknown_tags;
  // SE-Sync's objective reads only the diagonal information blocks, which a PSD repair would
  // change.
  const std::string indefinite = args.indefinite != "auto"                     ? args.indefinite
                                 : options.objective == ObjectiveKind::kSeSync ? "keep"
                                                                               : "repair";
  read_options.indefinite_information = indefinite == "keep"     ? IndefiniteInformation::kKeep
                                        : indefinite == "reject" ? IndefiniteInformation::kReject
                                                                 : IndefiniteInformation::kRepair;
  G2oFile file = ReadG2o(args.input, read_options);
  const double read_seconds = SecondsSince(read_start);
  const auto& report = file.report;
  if (!args.quiet) {
    std::cerr << "read " << args.input << ": " << report.dimension << "D, " << report.vertices_read
              << " vertices, " << report.edges_read << " edges";
    if (report.vertices_initialized)
      std::cerr << ", " << report.vertices_initialized << " vertices created from edges";
    if (report.information_repaired)
      std::cerr << ", " << report.information_repaired
                << " indefinite information matrices repaired to PSD";
    else if (report.information_indefinite)
      std::cerr << ", " << report.information_indefinite
                << " indefinite information matrices kept (only their diagonal blocks are used)";
    if (report.unknown_tags_skipped)
      std::cerr << ", " << report.unknown_tags_skipped << " unknown lines skipped";
    std::cerr << " (" << read_seconds << " s)\n";
  }

  const OptimizationSummary summary = Optimize(file.graph, options);
  EndProgress();

  double write_seconds = 0.0;
  if (!args.output.empty()) {
    const auto write_start = std::chrono::steady_clock::now();
    WriteG2o(args.output, file.graph);
    write_seconds = SecondsSince(write_start);
  }
  std::printf("%s\n", summary.BriefReport().c_str());
  if (args.verbose) std::fprintf(stderr, "%s\n", summary.solver_report.c_str());
  if (!summary.usable) std::fprintf(stderr, "cairn: warning: %s\n", summary.message.c_str());

  if (!args.stats_json.empty()) {
    nlohmann::json j;
    j["input"] = args.input;
    j["output"] = args.output;
    j["dimension"] = report.dimension;
    j["poses"] = summary.poses;
    j["edges"] = summary.edges;
    j["fixed_poses"] = summary.fixed_poses;
    j["objective_kind"] = ToString(summary.objective_kind);
    j["initialization"] = ToString(summary.initialization);
    j["solver"] = ToString(summary.solver);
    j["input_objective"] = summary.input_objective;
    j["initial_objective"] = summary.initial_objective;
    j["objective"] = summary.final_objective;
    j["iterations"] = summary.iterations;
    j["read_seconds"] = read_seconds;
    j["init_seconds"] = summary.init_seconds;
    j["solve_seconds"] = summary.solve_seconds;
    j["write_seconds"] = write_seconds;
    j["termination"] = ToString(summary.termination);
    j["usable"] = summary.usable;
    j["message"] = summary.message;
    j["information_repaired"] = report.information_repaired;
    j["information_indefinite"] = report.information_indefinite;
    j["vertices_initialized"] = report.vertices_initialized;
    j["threads"] = args.threads;
    std::ofstream out(args.stats_json);
    if (!out) throw InputError("--stats-json: cannot write " + args.stats_json);
    out << j.dump(2) << "\n";
  }
}

}  // namespace

void AddOptimizeCommand(CLI::App& app) {
  auto args = std::make_shared<OptimizeArgs>();
  CLI::App* cmd = app.add_subcommand("optimize", "Optimise a g2o pose graph (2D or 3D)");
  cmd->add_option("input", args->input, "Input pose graph (.g2o)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "Write the optimised graph here (.g2o)");
  cmd->add_option("--objective", args->objective,
                  "default (GTSAM/SE-Sync reading of the information), g2o (half-angle, the g2o "
                  "tool's chi2), se-sync (SE-Sync's chordal objective F)")
      ->check(CLI::IsMember({"default", "g2o", "se-sync"}))
      ->capture_default_str();
  cmd->add_option("--init", args->init, "Initialisation: chordal, odometry or none (file values)")
      ->check(CLI::IsMember({"chordal", "odometry", "none"}))
      ->capture_default_str();
  cmd->add_option("--solver", args->solver,
                  "Levenberg-Marquardt engine: sparse-lm (2D default/g2o objective without robust "
                  "losses, block-sparse Cholesky), ceres (any graph), auto = sparse-lm where it "
                  "applies, else ceres")
      ->check(CLI::IsMember({"auto", "ceres", "sparse-lm"}))
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations,
                  "Levenberg-Marquardt iterations at most")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--function-tolerance", args->function_tolerance,
                  "Stop when an iteration lowers the objective by less than this fraction "
                  "(default: 1e-6, 1e-9 for se-sync)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", args->threads, "Solver threads")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--odometry-loss", args->odometry_loss,
                  "Robust loss on odometry edges: none, huber[:S], cauchy[:S]")
      ->capture_default_str();
  cmd->add_option("--loop-loss", args->loop_loss,
                  "Robust loss on loop edges: none, huber[:S], cauchy[:S]")
      ->capture_default_str();
  cmd->add_option("--stats-json", args->stats_json, "Write the summary as JSON");
  cmd->add_flag("--skip-unknown-tags", args->skip_unknown_tags,
                "Skip (and count) lines with unknown tags instead of failing");
  cmd->add_option(
         "--indefinite-information", args->indefinite,
         "Indefinite information matrices: repair (nearest PSD), keep, reject; auto = keep "
         "for se-sync (which reads only the diagonal blocks), repair otherwise")
      ->check(CLI::IsMember({"auto", "repair", "keep", "reject"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "No progress or read report on stderr");
  cmd->add_flag("-v,--verbose", args->verbose, "Print the solver's full report on stderr");
  cmd->callback([args] { RunOptimize(*args); });
}

}  // namespace cairn::cli
