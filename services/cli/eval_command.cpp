// `cairn eval ate` and `cairn eval rpe`: trajectory accuracy with the TUM RGB-D benchmark rules
// (evaluation/trajectory_metrics.h), as a table on stdout, optionally JSON and an SVG plot
// (evaluation/trajectory_evaluation.h).

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cairn/evaluation/trajectory_evaluation.h"
#include "cairn/evaluation/trajectory_metrics.h"
#include "cairn/evaluation/trajectory_plots.h"
#include "cairn/graph/trajectory.h"
#include "cli/commands.h"

namespace cairn::cli {
namespace {

using evaluation::AteOptions;
using evaluation::AteResult;
using evaluation::ErrorStatistics;
using evaluation::EvaluatedFiles;
using evaluation::RpeOptions;
using evaluation::RpeResult;

struct CommonOptions {
  std::string gt_path;
  std::string est_path;
  std::string json_path;
  std::string plot_path;
  std::string duplicates = "last";
  double offset = 0.0;
  double scale = 1.0;
};

void AddCommonOptions(CLI::App* sub, CommonOptions* o) {
  sub->add_option("--gt", o->gt_path, "Ground-truth trajectory (TUM format)")->required();
  sub->add_option("--est", o->est_path, "Estimated trajectory (TUM format)")->required();
  sub->add_option("--offset", o->offset,
                  "Time offset added to the estimate's timestamps, s (default 0)");
  sub->add_option("--scale", o->scale,
                  "Fixed scale factor applied to the estimate's translations (default 1)");
  sub->add_option("--json", o->json_path, "Write the results as JSON to this file");
  sub->add_option("--plot", o->plot_path, "Write an SVG plot to this file");
  sub->add_option("--duplicate-stamps", o->duplicates,
                  "Repeated timestamps in a file: 'last' keeps the later line (the TUM tools' "
                  "rule, default), 'first' the earlier one, 'error' rejects the file")
      ->check(CLI::IsMember({"last", "first", "error"}));
}

struct LoadedTrajectory {
  Trajectory poses;
  TumReadStats stats;
};

LoadedTrajectory Load(const std::string& path, const std::string& duplicates, const char* what) {
  TumReadOptions options;
  if (duplicates == "error") {
    options.duplicates = DuplicateTimestamps::kError;
  } else if (duplicates == "first") {
    options.duplicates = DuplicateTimestamps::kKeepFirst;
  } else {
    options.duplicates = DuplicateTimestamps::kKeepLast;
  }
  LoadedTrajectory loaded;
  loaded.poses = ReadTumTrajectory(path, options, &loaded.stats);
  if (loaded.stats.duplicates > 0) {
    std::cerr << "cairn: note: " << what << " " << path << ": " << loaded.stats.duplicates
              << " repeated timestamp(s), first at line " << loaded.stats.first_duplicate_line
              << "; kept the " << (duplicates == "first" ? "earlier" : "later")
              << " pose (--duplicate-stamps)\n";
  }
  return loaded;
}

std::string Fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string BaseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

EvaluatedFiles Files(const CommonOptions& o, const LoadedTrajectory& gt,
                     const LoadedTrajectory& est) {
  return {o.gt_path, o.est_path, gt.poses.size(), est.poses.size(), o.duplicates};
}

// ---------------------------------------------------------------------------------------------
// eval ate

void RunAte(const CommonOptions& o, double max_difference) {
  const LoadedTrajectory gt = Load(o.gt_path, o.duplicates, "ground truth");
  const LoadedTrajectory est = Load(o.est_path, o.duplicates, "estimate");
  AteOptions options;
  options.max_difference = max_difference;
  options.offset = o.offset;
  options.scale = o.scale;
  const AteResult ate = evaluation::ComputeAte(gt.poses, est.poses, options);
  const ErrorStatistics& e = ate.error;

  std::cout << "ATE (TUM evaluate_ate.py rule: greedy association < " << max_difference
            << " s, rigid alignment of positions)\n"
            << "  ground truth  " << o.gt_path << "  (" << gt.poses.size() << " poses)\n"
            << "  estimate      " << o.est_path << "  (" << est.poses.size() << " poses)\n"
            << "  pairs         " << e.count << "\n"
            << "  rmse          " << Fixed(e.rmse, 6) << " m\n"
            << "  mean          " << Fixed(e.mean, 6) << " m\n"
            << "  median        " << Fixed(e.median, 6) << " m\n"
            << "  std           " << Fixed(e.std, 6) << " m\n"
            << "  min           " << Fixed(e.min, 6) << " m\n"
            << "  max           " << Fixed(e.max, 6) << " m\n";

  if (!o.json_path.empty())
    evaluation::WriteJsonFile(o.json_path, evaluation::AteJson(ate, options, Files(o, gt, est)));
  if (!o.plot_path.empty())
    evaluation::WriteAtePlot(gt.poses, est.poses, ate, o.scale,
                             BaseName(o.est_path) + " vs " + BaseName(o.gt_path), o.plot_path);
}

// ---------------------------------------------------------------------------------------------
// eval rpe

struct RpeCliOptions {
  double delta = 1.0;
  std::string unit = "s";
  bool all_pairs = false;
  std::size_t max_pairs = 10000;
};

void RunRpe(const CommonOptions& o, const RpeCliOptions& r) {
  const LoadedTrajectory gt = Load(o.gt_path, o.duplicates, "ground truth");
  const LoadedTrajectory est = Load(o.est_path, o.duplicates, "estimate");
  RpeOptions options;
  options.delta = r.delta;
  options.unit = *evaluation::RpeUnitFromString(r.unit);  // --delta-unit is checked by IsMember
  options.fixed_delta = !r.all_pairs;
  options.max_pairs = r.max_pairs;
  options.offset = o.offset;
  options.scale = o.scale;
  const RpeResult rpe = evaluation::ComputeRpe(gt.poses, est.poses, options);
  const ErrorStatistics& t = rpe.translation;
  const ErrorStatistics& a = rpe.rotation_deg;

  std::cout << "RPE (TUM evaluate_rpe.py rule, "
            << (r.all_pairs ? std::string("all pairs")
                            : "fixed delta " + Fixed(r.delta, 3) + " " + r.unit)
            << ")\n"
            << "  ground truth  " << o.gt_path << "  (" << gt.poses.size() << " poses)\n"
            << "  estimate      " << o.est_path << "  (" << est.poses.size() << " poses)\n"
            << "  pairs         " << rpe.pairs << "\n"
            << "                translation [m]   rotation [deg]\n";
  auto row = [](const char* name, double m, double deg) {
    char buffer[128];
    std::snprintf(buffer, sizeof(buffer), "  %-12s  %15s   %14s\n", name, Fixed(m, 6).c_str(),
                  Fixed(deg, 4).c_str());
    std::cout << buffer;
  };
  row("rmse", t.rmse, a.rmse);
  row("mean", t.mean, a.mean);
  row("median", t.median, a.median);
  row("std", t.std, a.std);
  row("min", t.min, a.min);
  row("max", t.max, a.max);

  if (!o.json_path.empty())
    evaluation::WriteJsonFile(o.json_path, evaluation::RpeJson(rpe, options, Files(o, gt, est)));
  if (!o.plot_path.empty())
    evaluation::WriteRpePlot(rpe, options, BaseName(o.est_path) + " vs " + BaseName(o.gt_path),
                             o.plot_path);
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval",
                                      "Evaluate an estimated trajectory against ground truth "
                                      "(TUM RGB-D benchmark rules)");
  eval->require_subcommand(1);

  // ate
  auto ate_common = std::make_shared<CommonOptions>();
  auto max_difference = std::make_shared<double>(0.02);
  CLI::App* ate = eval->add_subcommand(
      "ate", "Absolute trajectory error after rigid alignment (TUM evaluate_ate.py)");
  AddCommonOptions(ate, ate_common.get());
  ate->add_option("--max-difference", *max_difference,
                  "Largest timestamp difference for associating poses, s (default 0.02)");
  ate->callback([ate_common, max_difference] { RunAte(*ate_common, *max_difference); });

  // rpe
  auto rpe_common = std::make_shared<CommonOptions>();
  auto rpe_options = std::make_shared<RpeCliOptions>();
  CLI::App* rpe = eval->add_subcommand(
      "rpe", "Relative pose error / drift (TUM evaluate_rpe.py --fixed_delta)");
  AddCommonOptions(rpe, rpe_common.get());
  rpe->add_option("--delta", rpe_options->delta, "Pair spacing (default 1, with --delta-unit s)");
  rpe->add_option("--delta-unit", rpe_options->unit,
                  "Unit of --delta: s (seconds), m (path length), rad, deg (accumulated "
                  "rotation) or f (frames)")
      ->check(CLI::IsMember({"s", "m", "rad", "deg", "f"}));
  rpe->add_option("--max-pairs", rpe_options->max_pairs,
                  "At most this many pairs, an evenly spaced subset (0 = all; default 10000)");
  rpe->add_flag("--all-pairs", rpe_options->all_pairs,
                "Evaluate all pose pairs instead of a fixed delta (TUM default without "
                "--fixed_delta)");
  rpe->callback([rpe_common, rpe_options] { RunRpe(*rpe_common, *rpe_options); });
}

}  // namespace cairn::cli
