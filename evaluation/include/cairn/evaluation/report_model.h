#pragma once
// `cairn report`: a run folder, loaded and evaluated, and the tables that both report formats
// (report_html.cpp, report_markdown.cpp) show. The run-folder contract is documented in full in
// docs/run_folder.md; in short, a run folder DIR holds
//
//   DIR/trajectory.txt   required   TUM trajectory, the estimated pose T_world_camera of every
//                                   frame (`cairn odometry -o`)
//   DIR/groundtruth.txt  required   TUM ground truth; not read when --gt FILE is given
//                        unless --gt
//   DIR/keyframes.txt    optional   TUM trajectory of the keyframes (`--keyframes-out`)
//   DIR/stats.json       optional   frontend statistics as `cairn odometry --stats-json` writes
//                                   them; every key is optional, known keys must have their type
//   DIR/summary.json     optional   run summary: frames, keyframes, ate_rmse, rpe_trans_rmse,
//                                   seconds and any other scalar entries (`cairn demo`)
//   DIR/graph.g2o        optional   the keyframe pose graph (`--graph-out`)
//
// A missing optional file is recorded in RunData::notes and said in the report. A missing
// trajectory or ground truth, and any malformed file, is an InputError naming the file (and the
// line, "FILE:LINE: ...", where the reader knows it).
//
// Metrics follow the TUM RGB-D benchmark rules (graph/trajectory_metrics.h): ATE after a rigid
// alignment of the positions, RPE with a fixed delta (1 s by default, the TUM drift per second).

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cairn/evaluation/trajectory_metrics.h"
#include "cairn/graph/g2o_io.h"
#include "cairn/graph/trajectory.h"

namespace cairn::evaluation {

// File names inside a run folder.
inline constexpr const char* kRunTrajectory = "trajectory.txt";
inline constexpr const char* kRunGroundTruth = "groundtruth.txt";
inline constexpr const char* kRunKeyframes = "keyframes.txt";
inline constexpr const char* kRunStats = "stats.json";
inline constexpr const char* kRunSummary = "summary.json";
inline constexpr const char* kRunGraph = "graph.g2o";

struct ReportOptions {
  std::string groundtruth;       // --gt: ground truth for every run ("" = DIR/groundtruth.txt)
  double max_difference = 0.02;  // s, ATE timestamp association window (evaluate_ate.py)
  double rpe_delta = 1.0;        // RPE pair spacing, in rpe_unit
  std::string rpe_unit = "s";    // s, m, rad, deg or f (graph/trajectory_metrics.h)
};

// One file of the contract as found: where it was looked for, and what was read.
struct RunFileStatus {
  std::string role;  // "trajectory", "ground truth", ...
  std::string path;  // the path looked at
  bool present = false;
  std::string detail;  // e.g. "37 poses", "not present"
};

// A loaded and evaluated run folder.
struct RunData {
  std::string name;  // display name: the folder's name (its path if two runs share a name)
  std::string dir;   // the folder as given
  Trajectory estimate;
  Trajectory groundtruth;
  std::optional<Trajectory> keyframes;
  std::optional<nlohmann::ordered_json> stats;    // stats.json, keys in file order
  std::optional<nlohmann::ordered_json> summary;  // summary.json, keys in file order
  std::optional<G2oReadReport> graph;
  std::vector<RunFileStatus> files;  // the contract's files, in the order above
  std::vector<std::string> notes;    // missing optional files, repeated stamps, RPE failure
  AteResult ate;
  std::optional<RpeResult> rpe;  // empty when RPE could not be computed (see notes)
  std::string ate_description;   // e.g. "one-to-one timestamp association within 0.02 s"
  std::string rpe_description;   // e.g. "fixed delta 1 s"
};

// Loads the run folder `dir` and computes ATE and RPE. Throws InputError (ParseError with the
// line where known) naming the file for a missing trajectory or ground truth, a malformed file,
// a known stats.json / summary.json key of the wrong type, or an ATE that cannot be computed.
// An RPE that cannot be computed (e.g. a run shorter than the delta) is a note, not an error.
RunData LoadRun(const std::string& dir, const ReportOptions& options);

// A table as both formats render it: cells are plain text, not yet escaped.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> numeric;  // per column: right-aligned
  std::string note;           // a line shown under the table ("" = none)
};

// One row per run: name, frames, keyframes, ATE rmse, RPE trans/rot rmse, ms/frame.
Table RunsTable(const std::vector<RunData>& runs);
// The contract's files: role, path, present, what was read.
Table FilesTable(const RunData& run);
// pairs, rmse, mean, median, std, min, max (m).
Table AteTable(const RunData& run);
// pairs, trans_rmse, trans_mean (m), rot_rmse_deg, rot_mean_deg; no rows without an RPE.
Table RpeTable(const RunData& run);
// stats.json stage_ms_per_frame: stage, ms per frame, share of the frame total.
Table StageTable(const RunData& run);
// Frontend statistics from stats.json (known keys first, then any other scalar entries).
Table FrontendTable(const RunData& run);
// stats.json fallback_frames: frame, registration, reason (at most `limit` rows).
Table FallbackTable(const RunData& run, std::size_t limit = 50);
// Every scalar entry of summary.json (nested objects as dotted keys).
Table SummaryTable(const RunData& run);

// stats.json stage_ms_per_frame as (stage, ms per frame): the frontend's stages in pipeline order
// (detect_intensity, detect_depth, cluster, match, ransac, icp), any others in file order, then
// total and evaluation. Empty without it.
std::vector<std::pair<std::string, double>> StageTimes(const RunData& run);

// printf("%.*f") of a value; "n/a" for NaN.
std::string FormatFixed(double value, int decimals);

}  // namespace cairn::evaluation
