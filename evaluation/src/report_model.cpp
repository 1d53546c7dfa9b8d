// Over 400 lines: the run-folder loader and the report tables share its reading helpers.
#include "cairn/evaluation/report_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <utility>

#include "cairn/graph/error.h"

namespace cairn::evaluation {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

constexpr const char* kNotAvailable = "n/a";

// ---- JSON files ------------------------------------------------------------------------------

enum class JsonKind { kNumber, kString, kObject, kArray };

const char* KindName(JsonKind kind) {
  switch (kind) {
    case JsonKind::kNumber:
      return "a number";
    case JsonKind::kString:
      return "a string";
    case JsonKind::kObject:
      return "an object";
    case JsonKind::kArray:
      return "an array";
  }
  return "?";
}

bool HasKind(const ordered_json& value, JsonKind kind) {
  switch (kind) {
    case JsonKind::kNumber:
      return value.is_number();
    case JsonKind::kString:
      return value.is_string();
    case JsonKind::kObject:
      return value.is_object();
    case JsonKind::kArray:
      return value.is_array();
  }
  return false;
}

// Parses the JSON object in `path`; a syntax error is a ParseError at the line nlohmann reports.
ordered_json ReadJsonObject(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError("cannot open '" + path + "'");
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string text = buffer.str();
  ordered_json document;
  try {
    document = ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based position of the offending character.
    const std::size_t end = std::min<std::size_t>(e.byte, text.size());
    int line = 1;
    for (std::size_t k = 0; k + 1 < end; ++k) line += text[k] == '\n' ? 1 : 0;
    std::string message = e.what();
    const std::size_t bracket = message.find("] ");
    if (message.rfind("[json.exception", 0) == 0 && bracket != std::string::npos)
      message = message.substr(bracket + 2);
    throw ParseError(path, line, "malformed JSON: " + message);
  }
  if (!document.is_object()) throw InputError(path + ": expected a JSON object at the top level");
  return document;
}

// Known keys must have their type when present; null (how NaN is written) counts as absent.
void CheckKeys(const ordered_json& document, const std::string& path,
               const std::vector<std::pair<const char*, JsonKind>>& keys) {
  for (const auto& [key, kind] : keys) {
    const auto it = document.find(key);
    if (it == document.end() || it->is_null()) continue;
    if (!HasKind(*it, kind))
      throw InputError(path + ": '" + key + "' must be " + KindName(kind) + ", not " + it->dump());
  }
}

void CheckStats(const ordered_json& stats, const std::string& path) {
  CheckKeys(stats, path,
            {{"frames", JsonKind::kNumber},
             {"keyframes", JsonKind::kNumber},
             {"mode", JsonKind::kString},
             {"intrinsics", JsonKind::kString},
             {"clusters_per_frame", JsonKind::kNumber},
             {"matched_clusters", JsonKind::kNumber},
             {"matched_clusters_per_frame", JsonKind::kNumber},
             {"keypoints_kept", JsonKind::kNumber},
             {"keypoints_dropped", JsonKind::kNumber},
             {"fallbacks", JsonKind::kNumber},
             {"degenerate", JsonKind::kNumber},
             {"single_keypoint_frames", JsonKind::kNumber},
             {"dsig_frames", JsonKind::kNumber},
             {"ms_per_frame", JsonKind::kNumber},
             {"cluster_recall", JsonKind::kNumber},
             {"keypoint_recall", JsonKind::kNumber},
             {"stage_ms_per_frame", JsonKind::kObject},
             {"cluster_recall_counts", JsonKind::kObject},
             {"keypoint_recall_counts", JsonKind::kObject},
             {"fallback_frames", JsonKind::kArray}});
  if (const auto it = stats.find("stage_ms_per_frame"); it != stats.end() && it->is_object()) {
    for (const auto& [stage, value] : it->items()) {
      if (!value.is_number() && !value.is_null()) {
        std::ostringstream message;
        message << path << ": stage_ms_per_frame '" << stage << "' must be a number, not "
                << value.dump();
        throw InputError(message.str());
      }
    }
  }
  for (const char* counts : {"cluster_recall_counts", "keypoint_recall_counts"}) {
    if (const auto it = stats.find(counts); it != stats.end() && it->is_object()) {
      CheckKeys(*it, path + ": " + counts,
                {{"in_overlap", JsonKind::kNumber},
                 {"matched_correctly", JsonKind::kNumber},
                 {"matched_wrongly", JsonKind::kNumber},
                 {"precision", JsonKind::kNumber}});
    }
  }
  if (const auto it = stats.find("fallback_frames"); it != stats.end() && it->is_array()) {
    for (const ordered_json& entry : *it) {
      if (!entry.is_object())
        throw InputError(path + ": fallback_frames entries must be objects, not " + entry.dump());
      CheckKeys(entry, path + ": fallback_frames",
                {{"frame", JsonKind::kNumber},
                 {"registration", JsonKind::kString},
                 {"reason", JsonKind::kString}});
    }
  }
}

void CheckSummary(const ordered_json& summary, const std::string& path) {
  CheckKeys(summary, path,
            {{"frames", JsonKind::kNumber},
             {"keyframes", JsonKind::kNumber},
             {"ate_rmse", JsonKind::kNumber},
             {"rpe_trans_rmse", JsonKind::kNumber},
             {"rpe_rot_rmse_deg", JsonKind::kNumber},
             {"seconds", JsonKind::kNumber},
             {"ms_per_frame", JsonKind::kNumber}});
}

// The number at `key` (validated before); empty when absent or null.
std::optional<double> NumberAt(const std::optional<ordered_json>& document, const char* key) {
  if (!document) return std::nullopt;
  const auto it = document->find(key);
  if (it == document->end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

// A scalar JSON value as text: integers exactly, other numbers with 6 significant digits.
std::string ScalarText(const ordered_json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_null()) return kNotAvailable;
  if (value.is_number_integer()) return value.dump();
  if (value.is_number()) {
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), "%.6g", value.get<double>());
    return buffer;
  }
  if (value.is_array()) return "[" + std::to_string(value.size()) + " entries]";
  return value.dump();
}

std::string Count(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.0f", value);
  return buffer;
}

std::string Percent(double fraction) { return FormatFixed(100.0 * fraction, 1) + " %"; }

// ---- trajectories ------------------------------------------------------------------------------

// The TUM tools' rule for repeated stamps (the later line wins), said in the notes.
Trajectory ReadTrajectory(const std::string& path, const char* role, RunData* run) {
  TumReadOptions options;
  options.duplicates = DuplicateTimestamps::kKeepLast;
  TumReadStats stats;
  Trajectory trajectory = ReadTumTrajectory(path, options, &stats);
  if (stats.duplicates > 0) {
    run->notes.push_back(std::string(role) + " " + path + ": " + std::to_string(stats.duplicates) +
                         " repeated timestamp(s), first at line " +
                         std::to_string(stats.first_duplicate_line) +
                         "; the later pose was kept (TUM rule)");
  }
  return trajectory;
}

std::string PoseCount(const Trajectory& t) {
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "%zu %s, %.2f s", t.size(),
                t.size() == 1 ? "pose" : "poses",
                t.empty() ? 0.0 : t.back().timestamp - t.front().timestamp);
  return buffer;
}

std::string FolderName(const std::string& dir) {
  fs::path path = fs::path(dir).lexically_normal();
  if (path.filename().empty()) path = path.parent_path();  // "run/" -> "run"
  if (path.filename().empty() || path.filename() == "." || path.filename() == "..") {
    std::error_code ec;
    const fs::path absolute = fs::absolute(path, ec).lexically_normal();
    if (!ec && !absolute.filename().empty()) return absolute.filename().string();
    return dir;
  }
  return path.filename().string();
}

}  // namespace

std::string FormatFixed(double value, int decimals) {
  if (std::isnan(value)) return kNotAvailable;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

RunData LoadRun(const std::string& dir, const ReportOptions& options) {
  if (!fs::is_directory(dir)) throw InputError("--run " + dir + ": not a folder");
  RunData run;
  run.dir = dir;
  run.name = FolderName(dir);
  const fs::path folder(dir);
  auto in_folder = [&](const char* name) { return (folder / name).string(); };

  // Required: the estimate and the ground truth.
  const std::string trajectory_path = in_folder(kRunTrajectory);
  if (!fs::is_regular_file(trajectory_path)) {
    throw InputError(trajectory_path +
                     ": trajectory not found (a run folder needs trajectory.txt in TUM format; "
                     "see docs/run_folder.md)");
  }
  run.estimate = ReadTrajectory(trajectory_path, "trajectory", &run);
  run.files.push_back({"trajectory", trajectory_path, true, PoseCount(run.estimate)});

  const bool gt_given = !options.groundtruth.empty();
  const std::string gt_path = gt_given ? options.groundtruth : in_folder(kRunGroundTruth);
  if (!fs::is_regular_file(gt_path)) {
    throw InputError(gt_path + ": ground truth not found" +
                     (gt_given ? std::string(" (--gt)")
                               : std::string(" (put groundtruth.txt in the run folder or give "
                                             "--gt FILE)")));
  }
  run.groundtruth = ReadTrajectory(gt_path, "ground truth", &run);
  run.files.push_back({gt_given ? "ground truth (--gt)" : "ground truth", gt_path, true,
                       PoseCount(run.groundtruth)});

  // Optional files.
  auto missing = [&](const char* role, const std::string& path) {
    run.files.push_back({role, path, false, "not present"});
    run.notes.push_back(path + " not present: no " + role + " in this report");
  };
  const std::string keyframes_path = in_folder(kRunKeyframes);
  if (fs::is_regular_file(keyframes_path)) {
    run.keyframes = ReadTrajectory(keyframes_path, "keyframes", &run);
    run.files.push_back({"keyframes", keyframes_path, true, PoseCount(*run.keyframes)});
  } else {
    missing("keyframes", keyframes_path);
  }
  const std::string stats_path = in_folder(kRunStats);
  if (fs::is_regular_file(stats_path)) {
    run.stats = ReadJsonObject(stats_path);
    CheckStats(*run.stats, stats_path);
    run.files.push_back(
        {"frontend statistics", stats_path, true, std::to_string(run.stats->size()) + " entries"});
  } else {
    missing("frontend statistics", stats_path);
  }
  const std::string summary_path = in_folder(kRunSummary);
  if (fs::is_regular_file(summary_path)) {
    run.summary = ReadJsonObject(summary_path);
    CheckSummary(*run.summary, summary_path);
    run.files.push_back(
        {"run summary", summary_path, true, std::to_string(run.summary->size()) + " entries"});
  } else {
    missing("run summary", summary_path);
  }
  const std::string graph_path = in_folder(kRunGraph);
  if (fs::is_regular_file(graph_path)) {
    run.graph = ReadG2o(graph_path).report;
    run.files.push_back({"pose graph", graph_path, true,
                         std::to_string(run.graph->dimension) + "D, " +
                             std::to_string(run.graph->vertices_read) + " vertices, " +
                             std::to_string(run.graph->edges_read) + " edges"});
  } else {
    missing("pose graph", graph_path);
  }

  // Metrics.
  AteOptions ate_options;
  ate_options.max_difference = options.max_difference;
  try {
    run.ate = ComputeAte(run.groundtruth, run.estimate, ate_options);
  } catch (const InputError& e) {
    throw InputError("ATE of " + trajectory_path + " against " + gt_path + ": " + e.what());
  }
  run.ate_description = "one-to-one timestamp association within " +
                        ScalarText(ordered_json(options.max_difference)) + " s";
  RpeOptions rpe_options;
  rpe_options.delta = options.rpe_delta;
  const std::optional<RpeOptions::Unit> rpe_unit = RpeUnitFromString(options.rpe_unit);
  if (!rpe_unit)
    throw InputError("rpe_unit: '" + options.rpe_unit +
                     "' is not a unit (use s, m, rad, deg or f)");
  rpe_options.unit = *rpe_unit;
  run.rpe_description =
      "fixed delta " + ScalarText(ordered_json(options.rpe_delta)) + " " + options.rpe_unit;
  try {
    run.rpe = ComputeRpe(run.groundtruth, run.estimate, rpe_options);
  } catch (const InputError& e) {
    run.notes.push_back(std::string("RPE (") + run.rpe_description + ") not computed: " + e.what());
  }

  // A summary that disagrees with the recomputed ATE is worth a word (e.g. another ground truth).
  if (const std::optional<double> ate = NumberAt(run.summary, "ate_rmse")) {
    if (std::abs(*ate - run.ate.error.rmse) > 1e-6 * std::max(1.0, std::abs(*ate))) {
      run.notes.push_back("summary.json says ate_rmse " + FormatFixed(*ate, 6) +
                          " m; recomputed here: " + FormatFixed(run.ate.error.rmse, 6) + " m");
    }
  }
  return run;
}

// ---- tables
// --------------------------------------------------------------------------------------

Table RunsTable(const std::vector<RunData>& runs) {
  Table table;
  table.header = {
      "run",     "frames", "keyframes", "ATE rmse [m]", "RPE trans rmse [m]", "RPE rot rmse [deg]",
      "ms/frame"};
  table.numeric = {false, true, true, true, true, true, true};
  for (const RunData& run : runs) {
    std::optional<double> frames = NumberAt(run.stats, "frames");
    if (!frames) frames = NumberAt(run.summary, "frames");
    std::optional<double> keyframes = NumberAt(run.stats, "keyframes");
    if (!keyframes) keyframes = NumberAt(run.summary, "keyframes");
    if (!keyframes && run.keyframes) keyframes = static_cast<double>(run.keyframes->size());
    std::optional<double> ms = NumberAt(run.stats, "ms_per_frame");
    if (!ms) ms = NumberAt(run.summary, "ms_per_frame");
    table.rows.push_back({run.name, frames ? Count(*frames) : std::to_string(run.estimate.size()),
                          keyframes ? Count(*keyframes) : kNotAvailable,
                          FormatFixed(run.ate.error.rmse, 6),
                          run.rpe ? FormatFixed(run.rpe->translation.rmse, 6) : kNotAvailable,
                          run.rpe ? FormatFixed(run.rpe->rotation_deg.rmse, 4) : kNotAvailable,
                          ms ? FormatFixed(*ms, 1) : kNotAvailable});
  }
  table.note =
      "frames and keyframes from stats.json, else summary.json; ms/frame is the frontend's wall "
      "time per frame (stats.json ms_per_frame).";
  return table;
}

Table FilesTable(const RunData& run) {
  Table table;
  table.header = {"file", "path", "present", "read"};
  table.numeric = {false, false, false, false};
  for (const RunFileStatus& f : run.files)
    table.rows.push_back({f.role, f.path, f.present ? "yes" : "no", f.detail});
  return table;
}

Table AteTable(const RunData& run) {
  const ErrorStatistics& e = run.ate.error;
  Table table;
  table.header = {"pairs", "rmse [m]", "mean [m]", "median [m]", "std [m]", "min [m]", "max [m]"};
  table.numeric = std::vector<bool>(7, true);
  table.rows.push_back({std::to_string(e.count), FormatFixed(e.rmse, 6), FormatFixed(e.mean, 6),
                        FormatFixed(e.median, 6), FormatFixed(e.std, 6), FormatFixed(e.min, 6),
                        FormatFixed(e.max, 6)});
  table.note = "TUM evaluate_ate.py rule, " + run.ate_description +
               ": rigid (SE(3), no scale) alignment of the positions, error per matched pair.";
  return table;
}

Table RpeTable(const RunData& run) {
  Table table;
  table.header = {"pairs", "trans_rmse [m]", "trans_mean [m]", "rot_rmse_deg", "rot_mean_deg"};
  table.numeric = std::vector<bool>(5, true);
  if (run.rpe) {
    const RpeResult& r = *run.rpe;
    table.rows.push_back({std::to_string(r.pairs), FormatFixed(r.translation.rmse, 6),
                          FormatFixed(r.translation.mean, 6), FormatFixed(r.rotation_deg.rmse, 4),
                          FormatFixed(r.rotation_deg.mean, 4)});
  }
  table.note = "TUM evaluate_rpe.py rule, " + run.rpe_description +
               ": E = (P_j^-1 P_i)^-1 (Q_j^-1 Q_i), estimate P, ground truth Q.";
  return table;
}

std::vector<std::pair<std::string, double>> StageTimes(const RunData& run) {
  std::vector<std::pair<std::string, double>> stages;
  if (!run.stats) return stages;
  const auto it = run.stats->find("stage_ms_per_frame");
  if (it == run.stats->end() || !it->is_object()) return stages;
  for (const auto& [stage, value] : it->items()) {
    if (value.is_number()) stages.emplace_back(stage, value.get<double>());
  }
  // Pipeline order for the frontend's stages (its JSON writer sorts keys), other stages after
  // them in file order, then the frame total and the evaluation outside it.
  static const char* const kOrder[] = {"depth_time", "detect_intensity", "detect_depth", "cluster",
                                       "match",      "ransac",           "icp"};
  auto rank = [](const std::string& stage) {
    for (std::size_t k = 0; k < std::size(kOrder); ++k) {
      if (stage == kOrder[k]) return k;
    }
    if (stage == "total") return std::size(kOrder) + 2;
    if (stage == "evaluation") return std::size(kOrder) + 3;
    return std::size(kOrder) + 1;
  };
  std::stable_sort(stages.begin(), stages.end(),
                   [&](const auto& a, const auto& b) { return rank(a.first) < rank(b.first); });
  return stages;
}

Table StageTable(const RunData& run) {
  Table table;
  table.header = {"stage", "ms/frame", "share of total"};
  table.numeric = {false, true, true};
  const auto stages = StageTimes(run);
  double total = 0.0;
  double attributed = 0.0;
  bool has_total = false;
  bool has_evaluation = false;
  for (const auto& [stage, ms] : stages) {
    if (stage == "total") {
      total = ms;
      has_total = true;
    } else if (stage == "evaluation") {
      has_evaluation = true;
    } else {
      attributed += ms;
    }
  }
  const bool unattributed = has_total && total - attributed > 0.0005;
  for (const auto& [stage, ms] : stages) {
    if (stage == "total" && unattributed) {
      table.rows.push_back({"(not in a stage)", FormatFixed(total - attributed, 3),
                            total > 0.0 ? Percent((total - attributed) / total) : ""});
    }
    std::string share;
    if (stage == "evaluation") {
      share = "outside total";
    } else if (has_total && total > 0.0) {
      share = Percent(ms / total);
    }
    table.rows.push_back({stage, FormatFixed(ms, 3), share});
  }
  std::string note;
  if (const std::optional<double> ms = NumberAt(run.stats, "ms_per_frame"))
    note = "Wall time per frame: " + FormatFixed(*ms, 1) + " ms (stats.json ms_per_frame).";
  if (has_evaluation) {
    note += std::string(note.empty() ? "" : " ") +
            "evaluation is the recall measurement against synthetic truth, not part of total.";
  }
  table.note = note;
  return table;
}

Table FrontendTable(const RunData& run) {
  Table table;
  table.header = {"statistic", "value"};
  table.numeric = {false, true};
  if (!run.stats) return table;
  const ordered_json& s = *run.stats;
  std::vector<std::string> absent;
  auto value = [&](const char* key) -> const ordered_json* {
    const auto it = s.find(key);
    if (it == s.end()) {
      absent.push_back(key);
      return nullptr;
    }
    return &*it;
  };
  auto plain = [&](const char* label, const char* key) {
    if (const ordered_json* v = value(key)) table.rows.push_back({label, ScalarText(*v)});
  };
  auto fixed = [&](const char* label, const char* key, int decimals) {
    if (const ordered_json* v = value(key)) {
      table.rows.push_back(
          {label, v->is_number() ? FormatFixed(v->get<double>(), decimals) : ScalarText(*v)});
    }
  };
  auto recall = [&](const char* label, const char* key, const char* counts_key) {
    const ordered_json* v = value(key);
    if (!v) return;
    std::string text = v->is_number() ? Percent(v->get<double>()) : ScalarText(*v);
    const auto counts = s.find(counts_key);
    if (counts != s.end() && counts->is_object()) {
      auto number = [&](const char* name) {
        const auto c = counts->find(name);
        return c != counts->end() && c->is_number() ? Count(c->get<double>()) : kNotAvailable;
      };
      text += " (" + number("matched_correctly") + " of " + number("in_overlap") +
              " in the overlap; " + number("matched_wrongly") + " wrong";
      const auto precision = counts->find("precision");
      if (precision != counts->end() && precision->is_number())
        text += "; precision " + Percent(precision->get<double>());
      text += ")";
    }
    table.rows.push_back({label, text});
  };

  plain("frames", "frames");
  plain("keyframes", "keyframes");
  plain("mode", "mode");
  plain("intrinsics", "intrinsics");
  fixed("clusters per frame", "clusters_per_frame", 2);
  plain("matched clusters", "matched_clusters");
  fixed("matched clusters per frame", "matched_clusters_per_frame", 2);
  plain("keypoints kept", "keypoints_kept");
  plain("keypoints dropped", "keypoints_dropped");
  {
    const auto kept = NumberAt(run.stats, "keypoints_kept");
    const auto dropped = NumberAt(run.stats, "keypoints_dropped");
    if (kept && dropped && *kept + *dropped > 0.0)
      table.rows.push_back({"keypoints dropped (share)", Percent(*dropped / (*kept + *dropped))});
  }
  plain("fallbacks", "fallbacks");
  plain("degenerate frames", "degenerate");
  plain("single-keypoint frames", "single_keypoint_frames");
  plain("dSig frames", "dsig_frames");
  fixed("ms per frame", "ms_per_frame", 1);
  recall("cluster recall", "cluster_recall", "cluster_recall_counts");
  recall("keypoint recall", "keypoint_recall", "keypoint_recall_counts");

  // Any other scalar entry, as written.
  static const char* const kShown[] = {"frames",
                                       "keyframes",
                                       "mode",
                                       "intrinsics",
                                       "clusters_per_frame",
                                       "matched_clusters",
                                       "matched_clusters_per_frame",
                                       "keypoints_kept",
                                       "keypoints_dropped",
                                       "fallbacks",
                                       "degenerate",
                                       "single_keypoint_frames",
                                       "dsig_frames",
                                       "ms_per_frame",
                                       "cluster_recall",
                                       "keypoint_recall",
                                       "cluster_recall_counts",
                                       "keypoint_recall_counts",
                                       "stage_ms_per_frame",
                                       "fallback_frames"};
  for (const auto& [key, v] : s.items()) {
    bool shown = false;
    for (const char* k : kShown) shown = shown || key == k;
    if (!shown && !v.is_object()) table.rows.push_back({key, ScalarText(v)});
  }
  // Recall is only measured on synthetic sources; its absence is not worth a note.
  std::vector<std::string> worth_saying;
  for (const std::string& key : absent) {
    if (key != "cluster_recall" && key != "keypoint_recall") worth_saying.push_back(key);
  }
  if (!worth_saying.empty()) {
    std::string note = "Not in stats.json:";
    for (const std::string& key : worth_saying) note += " " + key;
    table.note = note + ".";
  }
  return table;
}

Table FallbackTable(const RunData& run, std::size_t limit) {
  Table table;
  table.header = {"frame", "registration", "reason"};
  table.numeric = {true, false, false};
  if (!run.stats) return table;
  const auto it = run.stats->find("fallback_frames");
  if (it == run.stats->end() || !it->is_array()) return table;
  for (const ordered_json& entry : *it) {
    if (table.rows.size() == limit) {
      table.note = std::to_string(it->size() - limit) + " more not shown (stats.json).";
      break;
    }
    auto field = [&](const char* key) {
      const auto f = entry.find(key);
      return f == entry.end() ? std::string(kNotAvailable) : ScalarText(*f);
    };
    table.rows.push_back({field("frame"), field("registration"), field("reason")});
  }
  return table;
}

Table SummaryTable(const RunData& run) {
  Table table;
  table.header = {"entry", "value"};
  table.numeric = {false, true};
  if (!run.summary) return table;
  std::vector<std::pair<std::string, const ordered_json*>> pending;
  for (const auto& [key, v] : run.summary->items()) pending.emplace_back(key, &v);
  // Depth-first over nested objects, keeping file order.
  for (std::size_t k = 0; k < pending.size(); ++k) {
    const std::string key = pending[k].first;
    const ordered_json* v = pending[k].second;
    if (v->is_object()) {
      std::vector<std::pair<std::string, const ordered_json*>> children;
      for (const auto& [child, cv] : v->items()) {
        std::string dotted = key;
        dotted += '.';
        dotted += child;
        children.emplace_back(std::move(dotted), &cv);
      }
      pending.insert(pending.begin() + static_cast<std::ptrdiff_t>(k) + 1, children.begin(),
                     children.end());
      continue;
    }
    table.rows.push_back({key, ScalarText(*v)});
  }
  return table;
}

}  // namespace cairn::evaluation
