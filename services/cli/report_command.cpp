// cairn report --run DIR [--run DIR2 ...] [--gt FILE] [--out FILE.html]: the accuracy report of
// one or more run folders (report_model.h, docs/run_folder.md) as a self-contained HTML page and a
// Markdown file beside it. One run: DIR/report.html and DIR/report.md by default. Several runs:
// --out is required, and a table across the runs comes first.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "cairn/evaluation/report_model.h"
#include "cairn/evaluation/report_render.h"
#include "cairn/graph/error.h"
#include "cli/commands.h"

namespace cairn::cli {
namespace {

using evaluation::FormatFixed;
using evaluation::LoadRun;
using evaluation::ReportOptions;
using evaluation::RunData;
using evaluation::WriteReportFiles;

namespace fs = std::filesystem;

struct ReportArgs {
  std::vector<std::string> runs;
  std::string out;
  ReportOptions options;
};

void RunReport(const ReportArgs& args) {
  if (args.runs.size() > 1 && args.out.empty())
    throw InputError("several --run folders: give --out FILE.html for the combined report");
  const fs::path html_path =
      args.out.empty() ? fs::path(args.runs.front()) / "report.html" : fs::path(args.out);
  if (html_path.extension() == ".md")
    throw InputError("--out " + args.out + ": give a .html file name");

  std::vector<RunData> runs;
  runs.reserve(args.runs.size());
  for (const std::string& dir : args.runs) runs.push_back(LoadRun(dir, args.options));
  // Runs in folders of the same name are told apart by the paths given.
  std::multiset<std::string> names;
  for (const RunData& run : runs) names.insert(run.name);
  for (RunData& run : runs) {
    if (names.count(run.name) > 1) run.name = run.dir;
  }

  const std::string md_path = WriteReportFiles(runs, html_path.string());

  for (const RunData& run : runs) {
    std::cout << "report: " << run.name << ": ATE rmse " << FormatFixed(run.ate.error.rmse, 6)
              << " m (" << run.ate.error.count << " pairs)";
    if (run.rpe) {
      std::cout << ", RPE " << FormatFixed(run.rpe->translation.rmse, 6) << " m, "
                << FormatFixed(run.rpe->rotation_deg.rmse, 4) << " deg (" << run.rpe_description
                << ")";
    }
    std::cout << "\n";
    for (const std::string& note : run.notes) std::cout << "  note: " << note << "\n";
  }
  std::cout << "report: wrote " << html_path.string() << " and " << md_path << "\n";
}

}  // namespace

void AddReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Accuracy report of run folders (trajectory.txt, groundtruth.txt, stats.json, ...; see "
      "docs/run_folder.md) as self-contained HTML and Markdown");
  cmd->add_option("--run", args->runs, "Run folder (repeat for a table across runs)")
      ->required()
      ->take_all();
  cmd->add_option("--gt", args->options.groundtruth,
                  "Ground truth (TUM format) for every run, instead of DIR/groundtruth.txt");
  cmd->add_option("--out", args->out,
                  "HTML file to write; the Markdown goes beside it with .md (default with one "
                  "run: DIR/report.html)");
  cmd->add_option("--max-difference", args->options.max_difference,
                  "ATE timestamp association window, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--rpe-delta", args->options.rpe_delta,
                  "RPE pair spacing in --rpe-unit (1 s: the TUM drift per second)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--rpe-unit", args->options.rpe_unit,
                  "Unit of --rpe-delta: s, m, rad, deg or f (frames)")
      ->check(CLI::IsMember({"s", "m", "rad", "deg", "f"}))
      ->capture_default_str();
  cmd->callback([args] { RunReport(*args); });
}

}  // namespace cairn::cli
