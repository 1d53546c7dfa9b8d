// Runs the built `cairn` binary (CAIRN_BINARY): `cairn report` on run folders made here from a
// synthetic trajectory with a known error.
//
// The ground truth is a circle of kPoses poses in the z = 0 plane. The estimate is the ground
// truth moved by a rigid transform, with each position first offset along z by +e, -e, +2e, -2e
// (repeating). Those offsets have zero mean and are orthogonal to the circle's cos/sin terms (for
// kPoses a multiple of 4), so the best rigid alignment is exactly the transform's inverse and the
// ATE errors are e and 2e, half each: rmse e*sqrt(2.5), mean = median = 1.5e, std 0.5e.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cairn/evaluation/trajectory_metrics.h"
#include "cairn/graph/trajectory.h"
#include "common/cli_runner.h"
#include "common/test_data.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;
using evaluation::ComputeRpe;
using evaluation::RpeResult;
using test::Quote;
using test::ReadAll;
using test::RunCairn;
using test::RunResult;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr std::size_t kPoses = 120;  // a multiple of 4 (see above)
constexpr double kRate = 30.0;       // Hz
constexpr double kRadius = 2.0;      // m
constexpr double kPi = 3.14159265358979323846;

Trajectory Circle() {
  Trajectory t;
  for (std::size_t k = 0; k < kPoses; ++k) {
    const double theta = 2.0 * kPi * static_cast<double>(k) / static_cast<double>(kPoses);
    t.push_back({100.0 + static_cast<double>(k) / kRate,
                 Pose3::FromRotationVector(
                     Eigen::Vector3d(0.0, 0.0, theta + kPi / 2),
                     Eigen::Vector3d(kRadius * std::cos(theta), kRadius * std::sin(theta), 0.0))});
  }
  return t;
}

Trajectory PerturbedEstimate(const Trajectory& gt, double e) {
  const Pose3 T_est_gt =
      Pose3::FromRotationVector(Eigen::Vector3d(0.3, -0.2, 0.9), Eigen::Vector3d(1.0, -2.0, 0.5));
  const double pattern[4] = {1.0, -1.0, 2.0, -2.0};
  Trajectory est;
  for (std::size_t k = 0; k < gt.size(); ++k) {
    Pose3 moved = gt[k].T_world_body;
    moved.translation.z() += pattern[k % 4] * e;
    est.push_back({gt[k].timestamp, T_est_gt * moved});
  }
  return est;
}

// stats.json as `cairn odometry --stats-json` writes it.
nlohmann::ordered_json OdometryStats(const std::string& mode) {
  nlohmann::ordered_json stats = {
      {"frames", kPoses},
      {"keyframes", 12},
      {"mode", mode},
      {"clusters_per_frame", 5.25},
      {"matched_clusters", 480},
      {"matched_clusters_per_frame", 4.0},
      {"keypoints_kept", 9000},
      {"keypoints_dropped", 1000},
      {"fallbacks", 1},
      {"degenerate", 0},
      {"single_keypoint_frames", 2},
      {"dsig_frames", 0},
      {"fallback_frames",
       {{{"frame", 17}, {"registration", "previous-frame"}, {"reason", "too few matches"}}}},
      {"ms_per_frame", 42.5},
      {"stage_ms_per_frame",
       {{"detect_intensity", 12.0},
        {"detect_depth", 6.0},
        {"cluster", 4.0},
        {"match", 3.0},
        {"ransac", 2.0},
        {"icp", 10.0},
        {"total", 40.0},
        {"evaluation", 1.5}}},
      {"intrinsics", "camera.json"},
      {"cluster_recall", 0.9},
      {"cluster_recall_counts",
       {{"in_overlap", 100},
        {"matched_correctly", 90},
        {"matched_wrongly", 2},
        {"recall", 0.9},
        {"precision", 0.978}}},
      {"keypoint_recall", 0.5}};
  return stats;
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

// A complete run folder with per-pose error amplitude e (no graph.g2o).
void MakeRun(const fs::path& dir, double e, const std::string& mode = "sift") {
  fs::create_directories(dir);
  const Trajectory gt = Circle();
  WriteTumTrajectory((dir / "groundtruth.txt").string(), gt);
  const Trajectory est = PerturbedEstimate(gt, e);
  WriteTumTrajectory((dir / "trajectory.txt").string(), est);
  Trajectory keyframes;
  for (std::size_t k = 0; k < est.size(); k += 10) keyframes.push_back(est[k]);
  WriteTumTrajectory((dir / "keyframes.txt").string(), keyframes);
  WriteFile(dir / "stats.json", OdometryStats(mode).dump(2));
  const nlohmann::ordered_json summary = {
      {"frames", kPoses},       {"keyframes", 12}, {"ate_rmse", e * std::sqrt(2.5)},
      {"rpe_trans_rmse", 0.01}, {"seconds", 5.1},  {"solver", {{"iterations", 7}}}};
  WriteFile(dir / "summary.json", summary.dump(2));
}

std::size_t CountOf(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The text from `open` (inclusive) to the next `close` (inclusive); "" if absent.
std::string Between(const std::string& text, const std::string& open, const std::string& close,
                    std::size_t from = 0) {
  const std::size_t a = text.find(open, from);
  if (a == std::string::npos) return "";
  const std::size_t b = text.find(close, a + open.size());
  if (b == std::string::npos) return "";
  return text.substr(a, b + close.size() - a);
}

// Every element is closed in order (a small XML tag-stack check).
void ExpectBalancedTags(const std::string& fragment) {
  std::vector<std::string> stack;
  for (std::size_t at = fragment.find('<'); at != std::string::npos;
       at = fragment.find('<', at + 1)) {
    const std::size_t end = fragment.find('>', at);
    ASSERT_NE(end, std::string::npos) << "unterminated tag";
    const std::string tag = fragment.substr(at + 1, end - at - 1);
    ASSERT_FALSE(tag.empty());
    if (tag[0] == '!' || tag[0] == '?') continue;
    if (tag.back() == '/') continue;  // self-closing
    const std::string name =
        tag.substr(tag[0] == '/' ? 1 : 0, tag.find_first_of(" \n/", 1) - (tag[0] == '/' ? 1 : 0));
    if (tag[0] == '/') {
      ASSERT_FALSE(stack.empty()) << "</" << name << "> without an opening tag";
      EXPECT_EQ(stack.back(), name);
      stack.pop_back();
    } else {
      stack.push_back(name);
    }
  }
  EXPECT_TRUE(stack.empty()) << stack.size() << " unclosed, first <" << stack.front() << ">";
}

// The number of points in a path's d attribute ("M x y L x y ...").
std::size_t PathPoints(const std::string& path_element) {
  const std::string d = Between(path_element, "d=\"", "\"");
  return CountOf(d, "M") + CountOf(d, "L");
}

// The rows of the Markdown table that follows `heading`.
std::vector<std::string> MarkdownTableRows(const std::string& md, const std::string& heading) {
  std::vector<std::string> rows;
  std::size_t at = md.find(heading);
  if (at == std::string::npos) return rows;
  at = md.find("\n|", at);
  while (at != std::string::npos && at + 1 < md.size() && md[at + 1] == '|') {
    const std::size_t end = md.find('\n', at + 1);
    rows.push_back(md.substr(at + 1, end - at - 1));
    at = end;
  }
  // Header and separator first.
  if (rows.size() >= 2) rows.erase(rows.begin(), rows.begin() + 2);
  return rows;
}

class ReportCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::TempDir("report_cli"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

TEST_F(ReportCli, OneRunHasTheKnownAteInHtmlAndMarkdown) {
  const fs::path run = dir_ / "circle";
  MakeRun(run, 0.01);
  const RunResult r = RunCairn("report --run " + Quote(run.string()), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("ATE rmse 0.015811 m (120 pairs)"));
  ASSERT_TRUE(fs::exists(run / "report.html"));
  ASSERT_TRUE(fs::exists(run / "report.md"));
  const std::string html = ReadAll(run / "report.html");
  const std::string md = ReadAll(run / "report.md");

  // e = 0.01: rmse 0.01 * sqrt(2.5), mean = median 0.015, std 0.005, min 0.01, max 0.02.
  const std::string ate_html = Between(html, "<table class=\"ate\">", "</table>");
  for (const char* cell :
       {">120<", ">0.015811<", ">0.015000<", ">0.005000<", ">0.010000<", ">0.020000<"}) {
    EXPECT_THAT(ate_html, HasSubstr(cell)) << cell;
  }
  EXPECT_THAT(md, HasSubstr("| 120 | 0.015811 | 0.015000 | 0.015000 | 0.005000 | 0.010000 | "
                            "0.020000 |"));

  // RPE (1 s) as the library computes it, to the printed digits.
  const RpeResult rpe = ComputeRpe(Circle(), PerturbedEstimate(Circle(), 0.01));
  char rpe_row[160];
  std::snprintf(rpe_row, sizeof(rpe_row), "| %zu | %.6f | %.6f | %.4f | %.4f |", rpe.pairs,
                rpe.translation.rmse, rpe.translation.mean, rpe.rotation_deg.rmse,
                rpe.rotation_deg.mean);
  EXPECT_THAT(md, HasSubstr(rpe_row));
  EXPECT_THAT(Between(html, "<table class=\"rpe\">", "</table>"),
              HasSubstr(">" + std::to_string(rpe.pairs) + "<"));

  // Timing and frontend statistics from stats.json.
  EXPECT_THAT(md, HasSubstr("| icp | 10.000 | 25.0 % |"));
  EXPECT_THAT(md, HasSubstr("| evaluation | 1.500 | outside total |"));
  EXPECT_THAT(md, HasSubstr("| (not in a stage) | 3.000 | 7.5 % |"));
  EXPECT_THAT(md, HasSubstr("| clusters per frame | 5.25 |"));
  EXPECT_THAT(md, HasSubstr("| keypoints dropped (share) | 10.0 % |"));
  EXPECT_THAT(md, HasSubstr("| cluster recall | 90.0 % (90 of 100 in the overlap; 2 wrong; "
                            "precision 97.8 %) |"));
  EXPECT_THAT(md, HasSubstr("| keypoint recall | 50.0 % |"));
  EXPECT_THAT(md, HasSubstr("| 17 | previous-frame | too few matches |"));
  EXPECT_THAT(md, HasSubstr("| solver.iterations | 7 |"));
  EXPECT_THAT(html, HasSubstr("<td>keypoints kept</td><td class=\"num\">9000</td>"));
  // The only optional file missing is the graph, and the report says so.
  EXPECT_THAT(md, HasSubstr("graph.g2o not present"));
  EXPECT_THAT(md, Not(HasSubstr("stats.json not present")));
  EXPECT_THAT(md, Not(HasSubstr("summary.json says")));  // its ate_rmse agrees
}

TEST_F(ReportCli, HtmlIsSelfContainedAndItsSvgsAreWellFormed) {
  const fs::path run = dir_ / "circle";
  MakeRun(run, 0.01);
  const RunResult r = RunCairn("report --run " + Quote(run.string()), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string html = ReadAll(run / "report.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_THAT(html, Not(HasSubstr("<script")));
  EXPECT_THAT(html, Not(HasSubstr("<link")));
  EXPECT_THAT(html, Not(HasSubstr("<img")));
  EXPECT_THAT(html, Not(HasSubstr("src=")));
  EXPECT_THAT(html, Not(HasSubstr("url(http")));
  EXPECT_THAT(html, Not(HasSubstr("<?xml")));  // the SVG prologs are stripped
  EXPECT_THAT(html, Not(HasSubstr("nan")));
  ExpectBalancedTags(Between(html, "<body>", "</body>"));

  // Trajectory, error over time and stage bars.
  EXPECT_EQ(CountOf(html, "<svg "), 3u);
  EXPECT_EQ(CountOf(html, "</svg>"), 3u);
  // Each plot clips to its own area.
  EXPECT_EQ(CountOf(html, "id=\"plot-area-run-1-trajectory\""), 1u);
  EXPECT_EQ(CountOf(html, "id=\"plot-area-run-1-error\""), 1u);
  EXPECT_EQ(CountOf(html, "id=\"plot-area\""), 0u);

  // Error over time: one polyline point per matched pair (the first path of the figure).
  const std::string error_svg = Between(html, "<figure id=\"run-1-error\">", "</figure>");
  ASSERT_FALSE(error_svg.empty());
  ExpectBalancedTags(error_svg);
  EXPECT_EQ(PathPoints(Between(error_svg, "<path ", "/>")), kPoses);
  // Trajectory: the aligned estimate is the last path (after the error segments and the truth).
  const std::string trajectory_svg = Between(html, "<figure id=\"run-1-trajectory\">", "</figure>");
  ASSERT_FALSE(trajectory_svg.empty());
  ExpectBalancedTags(trajectory_svg);
  const std::size_t last_path = trajectory_svg.rfind("<path ");
  ASSERT_NE(last_path, std::string::npos);
  EXPECT_EQ(PathPoints(Between(trajectory_svg, "<path ", "/>", last_path)), kPoses);
  EXPECT_THAT(trajectory_svg, HasSubstr("RMSE 0.0158 m (120 pairs)"));
  // Stage bars: one bar per stage of stats.json.
  const std::string stages_svg = Between(html, "<figure id=\"run-1-stages\">", "</figure>");
  ExpectBalancedTags(stages_svg);
  EXPECT_EQ(CountOf(stages_svg, "<rect "), 1u + 8u);  // background + 8 stages
  EXPECT_THAT(stages_svg, HasSubstr(">10.00 ms<"));
}

TEST_F(ReportCli, SeveralRunsGiveOneTableRowPerRun) {
  MakeRun(dir_ / "run_a", 0.01);
  MakeRun(dir_ / "run_b", 0.02, "orb");
  MakeRun(dir_ / "run_c", 0.03);
  const fs::path out = dir_ / "combined" / "all.html";
  const RunResult r =
      RunCairn("report --run " + Quote((dir_ / "run_a").string()) + " --run " +
                   Quote((dir_ / "run_b").string()) + " --run " + Quote((dir_ / "run_c").string()) +
                   " --out " + Quote(out.string()),
               dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string html = ReadAll(out);
  const std::string md = ReadAll(dir_ / "combined" / "all.md");

  const std::string runs_table = Between(html, "<table class=\"runs\">", "</table>");
  EXPECT_EQ(CountOf(runs_table, "<tr>"), 1u + 3u);
  EXPECT_THAT(runs_table, HasSubstr("<a href=\"#run-2\">run_b</a>"));
  const std::vector<std::string> rows = MarkdownTableRows(md, "## Runs");
  ASSERT_EQ(rows.size(), 3u) << md;
  EXPECT_THAT(rows[0], HasSubstr("run\\_a | 120 | 12 | 0.015811 |"));
  EXPECT_THAT(rows[1], HasSubstr("run\\_b | 120 | 12 | 0.031623 |"));
  EXPECT_THAT(rows[2], HasSubstr("run\\_c | 120 | 12 | 0.047434 |"));
  EXPECT_THAT(rows[0], HasSubstr("| 42.5 |"));
  // The runs table comes first, then a section per run with its own plots.
  EXPECT_LT(html.find("class=\"runs\""), html.find("id=\"run-1\""));
  EXPECT_EQ(CountOf(html, "<svg "), 9u);
  EXPECT_EQ(CountOf(html, "</svg>"), 9u);
  ExpectBalancedTags(Between(html, "<body>", "</body>"));

  // Several runs need --out.
  const RunResult no_out = RunCairn("report --run " + Quote((dir_ / "run_a").string()) + " --run " +
                                        Quote((dir_ / "run_b").string()),
                                    dir_);
  EXPECT_EQ(no_out.exit_code, 1);
  EXPECT_THAT(no_out.output, HasSubstr("--out"));
}

TEST_F(ReportCli, MissingGroundTruthOrTrajectoryIsAnErrorNamingThePath) {
  const fs::path run = dir_ / "no_gt";
  MakeRun(run, 0.01);
  fs::remove(run / "groundtruth.txt");
  RunResult r = RunCairn("report --run " + Quote(run.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("cairn: error: " + (run / "groundtruth.txt").string() +
                                  ": ground truth not found"));
  EXPECT_FALSE(fs::exists(run / "report.html"));

  const fs::path elsewhere = dir_ / "missing_gt.txt";
  r = RunCairn("report --run " + Quote(run.string()) + " --gt " + Quote(elsewhere.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(elsewhere.string() + ": ground truth not found (--gt)"));

  // --gt stands in for the missing file.
  WriteTumTrajectory(elsewhere.string(), Circle());
  r = RunCairn("report --run " + Quote(run.string()) + " --gt " + Quote(elsewhere.string()), dir_);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(ReadAll(run / "report.md"), HasSubstr("0.015811"));

  fs::remove(run / "trajectory.txt");
  r = RunCairn("report --run " + Quote(run.string()) + " --gt " + Quote(elsewhere.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr((run / "trajectory.txt").string() + ": trajectory not found"));

  r = RunCairn("report --run " + Quote((dir_ / "nowhere").string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr((dir_ / "nowhere").string() + ": not a folder"));
}

TEST_F(ReportCli, MalformedFilesAreNamed) {
  const fs::path run = dir_ / "bad";
  MakeRun(run, 0.01);
  const fs::path stats = run / "stats.json";

  WriteFile(stats, "{\n  \"frames\": 120,\n  \"keyframes\": ,\n}\n");
  RunResult r = RunCairn("report --run " + Quote(run.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(stats.string() + ":3: malformed JSON"));

  WriteFile(stats, "{\"frames\": \"many\"}");
  r = RunCairn("report --run " + Quote(run.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(stats.string() + ": 'frames' must be a number"));

  WriteFile(stats, "[1, 2]");
  r = RunCairn("report --run " + Quote(run.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(stats.string() + ": expected a JSON object"));

  // Missing keys are fine: only what is there is shown.
  WriteFile(stats, "{\"frames\": 120, \"recall_of_something_new\": 0.5}");
  r = RunCairn("report --run " + Quote(run.string()), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string md = ReadAll(run / "report.md");
  EXPECT_THAT(md, HasSubstr("| recall\\_of\\_something\\_new | 0.5 |"));
  EXPECT_THAT(md, HasSubstr("Not in stats.json: keyframes mode"));
  EXPECT_THAT(md, HasSubstr("No stage\\_ms\\_per\\_frame (stats.json has none)"));

  fs::remove(stats);
  WriteFile(run / "summary.json", "{\"seconds\": 1.0,");
  r = RunCairn("report --run " + Quote(run.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr((run / "summary.json").string() + ":1: malformed JSON"));
  fs::remove(run / "summary.json");

  WriteFile(run / "trajectory.txt",
            "# t x y z qx qy qz qw\n100 0 0 0 0 0 0 1\n101 0 0 0 0 0 x 1\n");
  r = RunCairn("report --run " + Quote(run.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr((run / "trajectory.txt").string() + ":3: "));

  MakeRun(run, 0.01);
  WriteFile(run / "graph.g2o", "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nEDGE_SE3:QUAT 0 7\n");
  r = RunCairn("report --run " + Quote(run.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr((run / "graph.g2o").string() + ":2: "));
}

TEST_F(ReportCli, StringsFromFilesAreEscaped) {
  const fs::path run = dir_ / "odd<b>&name";
  MakeRun(run, 0.01, "<script>alert(1)</script>");
  nlohmann::ordered_json stats = nlohmann::ordered_json::parse(ReadAll(run / "stats.json"));
  stats["fallback_frames"][0]["reason"] = "fewer than <3 matches & dark | \"quoted\"";
  stats["extra"] = "<i>x</i>";
  WriteFile(run / "stats.json", stats.dump());
  WriteFile(run / "summary.json", "{\"note\": \"a|b<c>&d\"}");
  const RunResult r = RunCairn("report --run " + Quote(run.string()), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string html = ReadAll(run / "report.html");
  const std::string md = ReadAll(run / "report.md");
  for (const std::string& text : {html, md}) {
    EXPECT_THAT(text, Not(HasSubstr("<script>")));
    EXPECT_THAT(text, Not(HasSubstr("<b>&")));
    EXPECT_THAT(text, Not(HasSubstr("<i>x")));
    EXPECT_THAT(text, Not(HasSubstr("<3")));
    EXPECT_THAT(text, Not(HasSubstr("<c>")));
    EXPECT_THAT(text, HasSubstr("&lt;script&gt;alert(1)&lt;/script&gt;"));
    EXPECT_THAT(text, HasSubstr("odd&lt;b&gt;&amp;name"));
  }
  EXPECT_THAT(html, HasSubstr("fewer than &lt;3 matches &amp; dark | &quot;quoted&quot;"));
  EXPECT_THAT(html, HasSubstr("<title>Cairn accuracy report: odd&lt;b&gt;&amp;name</title>"));
  EXPECT_THAT(md, HasSubstr("fewer than &lt;3 matches &amp; dark \\| \"quoted\""));
  EXPECT_THAT(md, HasSubstr("| note | a\\|b&lt;c&gt;&amp;d |"));
  ExpectBalancedTags(Between(html, "<body>", "</body>"));
}

TEST_F(ReportCli, MissingOptionalFilesAreSaid) {
  const fs::path run = dir_ / "bare";
  fs::create_directories(run);
  WriteTumTrajectory((run / "groundtruth.txt").string(), Circle());
  WriteTumTrajectory((run / "trajectory.txt").string(), PerturbedEstimate(Circle(), 0.01));
  const RunResult r = RunCairn("report --run " + Quote(run.string()), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string md = ReadAll(run / "report.md");
  for (const char* file : {"keyframes.txt", "stats.json", "summary.json", "graph.g2o"}) {
    EXPECT_THAT(md, HasSubstr(file + std::string(" not present"))) << file;
    EXPECT_THAT(r.output, HasSubstr(file + std::string(" not present"))) << file;
  }
  EXPECT_THAT(md, HasSubstr("No stats.json in the run folder."));
  EXPECT_THAT(md, HasSubstr("0.015811"));
  const std::string html = ReadAll(run / "report.html");
  EXPECT_EQ(CountOf(html, "<svg "), 2u);  // no stage timing without stats.json
  EXPECT_THAT(html, HasSubstr("<tr class=\"missing\">"));
}

TEST_F(ReportCli, ShortRunWithoutRpeStillReports) {
  // 0.5 s of poses: no pair is 1 s apart, so RPE is a note, not an error.
  const fs::path run = dir_ / "short";
  fs::create_directories(run);
  Trajectory gt = Circle();
  gt.resize(15);
  WriteTumTrajectory((run / "groundtruth.txt").string(), gt);
  WriteTumTrajectory((run / "trajectory.txt").string(), PerturbedEstimate(gt, 0.0));
  const RunResult r = RunCairn("report --run " + Quote(run.string()), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string md = ReadAll(run / "report.md");
  EXPECT_THAT(md, HasSubstr("RPE (fixed delta 1 s) not computed"));
  const RunResult frames =
      RunCairn("report --run " + Quote(run.string()) + " --rpe-delta 1 --rpe-unit f", dir_);
  ASSERT_EQ(frames.exit_code, 0) << frames.output;
  EXPECT_THAT(ReadAll(run / "report.md"), HasSubstr("TUM evaluate\\_rpe.py rule, fixed delta 1 f"));
}

}  // namespace
}  // namespace cairn
