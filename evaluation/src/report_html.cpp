// The HTML page of `cairn report` (report_render.h): inline CSS and SVG, no scripts.

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "cairn/evaluation/report_render.h"
#include "cairn/evaluation/svg_plot.h"
#include "cairn/evaluation/trajectory_plots.h"

namespace cairn::evaluation {
namespace {

constexpr const char* kCss = R"(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: #222; max-width: 1000px;
       margin: 24px auto; padding: 0 16px; line-height: 1.4; }
h1 { font-size: 26px; margin-bottom: 2px; }
h2 { font-size: 21px; border-bottom: 2px solid #dcdce4; padding-bottom: 4px; margin-top: 40px; }
h3 { font-size: 16px; margin: 26px 0 6px; }
p.lead { color: #555; margin-top: 0; }
table { border-collapse: collapse; margin: 6px 0; font-size: 14px; }
th, td { border: 1px solid #d4d4dc; padding: 4px 10px; text-align: left; vertical-align: top; }
th { background: #f0f0f5; font-weight: 600; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.missing td { color: #999; }
p.note { font-size: 12px; color: #666; margin: 2px 0 12px; max-width: 900px; }
ul.notes { font-size: 13px; color: #7a4f00; padding-left: 20px; }
figure { margin: 14px 0; }
figure svg { max-width: 100%; height: auto; border: 1px solid #e3e3ea; }
code { font-size: 13px; background: #f4f4f8; padding: 1px 4px; border-radius: 3px; }
)";

std::string Cell(const std::string& tag, const std::string& text, bool numeric) {
  return "<" + tag + (numeric ? " class=\"num\"" : "") + ">" + HtmlEscape(text) + "</" + tag + ">";
}

void WriteTable(std::ostringstream& out, const Table& table, const std::string& css_class,
                int missing_column = -1) {
  auto numeric = [&](std::size_t k) { return k < table.numeric.size() && table.numeric[k]; };
  out << "<table" << (css_class.empty() ? "" : " class=\"" + css_class + "\"") << ">\n<tr>";
  for (std::size_t k = 0; k < table.header.size(); ++k)
    out << Cell("th", table.header[k], numeric(k));
  out << "</tr>\n";
  for (const std::vector<std::string>& row : table.rows) {
    const bool missing = missing_column >= 0 &&
                         static_cast<std::size_t>(missing_column) < row.size() &&
                         row[static_cast<std::size_t>(missing_column)] == "no";
    out << (missing ? "<tr class=\"missing\">" : "<tr>");
    for (std::size_t k = 0; k < row.size(); ++k) out << Cell("td", row[k], numeric(k));
    out << "</tr>\n";
  }
  out << "</table>\n";
  if (!table.note.empty()) out << "<p class=\"note\">" << HtmlEscape(table.note) << "</p>\n";
}

// An SvgPlot document made fit to sit inside HTML: no XML prolog, and the clip path's id made
// unique, since every plot of the page would otherwise define and use id "plot-area".
std::string InlineSvg(std::string svg, const std::string& id_suffix) {
  if (svg.rfind("<?xml", 0) == 0) svg.erase(0, svg.find('\n') + 1);
  const std::string from = "plot-area";
  const std::string to = "plot-area-" + id_suffix;
  for (std::size_t at = svg.find(from); at != std::string::npos;
       at = svg.find(from, at + to.size())) {
    svg.replace(at, from.size(), to);
  }
  return svg;
}

// The position error of every matched pair over time, after the ATE alignment.
std::string ErrorOverTimeSvg(const RunData& run) {
  const AteResult& ate = run.ate;
  const double t0 = ate.timestamps.front();
  std::vector<Eigen::Vector2d> points;
  points.reserve(ate.errors.size());
  for (std::size_t k = 0; k < ate.errors.size(); ++k)
    points.emplace_back(ate.timestamps[k] - t0, ate.errors[k]);
  SvgPlot plot(960, 420);
  plot.SetTitle("Translation error over time: ATE RMSE " + FormatFixed(ate.error.rmse, 4) + " m");
  plot.SetSubtitle(run.name + " | position error of each matched pair after the rigid alignment");
  plot.SetXLabel("time since the first pair [s]");
  plot.SetYLabel("position error [m]");
  plot.SetIncludeZeroY(true);
  plot.AddLine(WithGaps(ate.timestamps, points, 5.0), {"#1f77b4", 1.4, 1.0, false},
               "error per pair");
  plot.AddHorizontalLine(ate.error.rmse, {"#d62728", 1.3, 0.9, true},
                         "RMSE " + FormatFixed(ate.error.rmse, 4) + " m");
  return plot.Render();
}

// A horizontal bar per stage (stats.json stage_ms_per_frame), value printed at the bar's end.
std::string StageBarsSvg(const std::vector<std::pair<std::string, double>>& stages) {
  const double width = 960.0;
  const double row = 28.0;
  const double top = 48.0;
  const double left = 190.0;
  const double right = 120.0;
  const double height = top + row * static_cast<double>(stages.size()) + 14.0;
  double longest = 0.0;
  for (const auto& stage : stages) longest = std::max(longest, stage.second);
  if (longest <= 0.0) longest = 1.0;
  const double span = width - left - right;

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height
      << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << width << "\" height=\"" << height
      << "\" fill=\"#ffffff\"/>\n"
      << "<text x=\"" << width / 2 << "\" y=\"28\" text-anchor=\"middle\" font-size=\"17\" "
      << "font-weight=\"bold\" fill=\"#222222\">Time per frame by stage [ms]</text>\n";
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const auto& [name, ms] = stages[k];
    const double y = top + row * static_cast<double>(k);
    const double w = std::max(0.0, ms) / longest * span;
    const char* fill = name == "total" ? "#555555" : name == "evaluation" ? "#b8b8c0" : "#1f77b4";
    svg << "<text x=\"" << left - 10 << "\" y=\"" << y + row / 2 + 4
        << "\" text-anchor=\"end\" font-size=\"13\" fill=\"#222222\">" << HtmlEscape(name)
        << "</text>\n"
        << "<rect x=\"" << left << "\" y=\"" << y + 5 << "\" width=\"" << w << "\" height=\""
        << row - 10 << "\" fill=\"" << fill << "\"/>\n"
        << "<text x=\"" << left + w + 6 << "\" y=\"" << y + row / 2 + 4
        << "\" font-size=\"12\" fill=\"#444444\">" << FormatFixed(ms, 2) << " ms</text>\n";
  }
  svg << "<line x1=\"" << left << "\" y1=\"" << top - 2 << "\" x2=\"" << left << "\" y2=\""
      << height - 10 << "\" stroke=\"#888888\" stroke-width=\"1\"/>\n"
      << "</svg>\n";
  return svg.str();
}

void WriteFigure(std::ostringstream& out, const std::string& id, const std::string& svg) {
  out << "<figure id=\"" << id << "\">\n" << svg << "</figure>\n";
}

void WriteRun(std::ostringstream& out, const RunData& run, std::size_t index, bool several) {
  const std::string id = "run-" + std::to_string(index + 1);
  out << "<section id=\"" << id << "\">\n<h2>"
      << (several ? "Run " + std::to_string(index + 1) + ": " : std::string("Run: "))
      << HtmlEscape(run.name) << "</h2>\n"
      << "<p class=\"lead\">Folder <code>" << HtmlEscape(run.dir)
      << "</code>: " << run.estimate.size() << " estimated poses against " << run.groundtruth.size()
      << " ground-truth poses.</p>\n";

  out << "<h3>Files</h3>\n";
  WriteTable(out, FilesTable(run), "files", 2);
  if (!run.notes.empty()) {
    out << "<ul class=\"notes\">\n";
    for (const std::string& note : run.notes) out << "<li>" << HtmlEscape(note) << "</li>\n";
    out << "</ul>\n";
  }

  out << "<h3>Absolute trajectory error (ATE)</h3>\n";
  WriteTable(out, AteTable(run), "ate");
  // The ground truth is drawn over the estimate's time span only: a short run on a long
  // sequence would otherwise be a speck on the whole sequence's path.
  Trajectory shown_gt;
  const double pad = 0.05;  // s
  for (const StampedPose& p : run.groundtruth) {
    if (p.timestamp >= run.estimate.front().timestamp - pad &&
        p.timestamp <= run.estimate.back().timestamp + pad)
      shown_gt.push_back(p);
  }
  if (shown_gt.size() < 2) shown_gt = run.groundtruth;
  const bool cut = shown_gt.size() < run.groundtruth.size();
  WriteFigure(out, id + "-trajectory",
              InlineSvg(RenderAtePlot(shown_gt, run.estimate, run.ate, 1.0,
                                      run.name + ": trajectory.txt vs ground truth" +
                                          (cut ? " (over the estimate's time span)" : "")),
                        id + "-trajectory"));
  WriteFigure(out, id + "-error", InlineSvg(ErrorOverTimeSvg(run), id + "-error"));

  out << "<h3>Relative pose error (RPE)</h3>\n";
  if (run.rpe) {
    WriteTable(out, RpeTable(run), "rpe");
  } else {
    out << "<p class=\"note\">Not computed (" << HtmlEscape(run.rpe_description)
        << "); see the notes above.</p>\n";
  }

  out << "<h3>Per-stage timing</h3>\n";
  const auto stages = StageTimes(run);
  if (stages.empty()) {
    out << "<p class=\"note\">No stage_ms_per_frame (stats.json "
        << (run.stats ? "has none" : "not present") << ").</p>\n";
  } else {
    WriteTable(out, StageTable(run), "stages");
    WriteFigure(out, id + "-stages", StageBarsSvg(stages));
  }

  out << "<h3>Frontend statistics</h3>\n";
  if (!run.stats) {
    out << "<p class=\"note\">No stats.json in the run folder.</p>\n";
  } else {
    WriteTable(out, FrontendTable(run), "frontend");
    const Table fallbacks = FallbackTable(run);
    if (!fallbacks.rows.empty()) {
      out << "<p>Frames that fell back:</p>\n";
      WriteTable(out, fallbacks, "fallbacks");
    }
  }

  if (run.summary) {
    out << "<h3>Run summary (summary.json)</h3>\n";
    WriteTable(out, SummaryTable(run), "summary");
  }
  out << "</section>\n";
}

}  // namespace

std::string HtmlEscape(const std::string& text) { return XmlEscape(text); }

std::string RenderHtmlReport(const std::vector<RunData>& runs) {
  const bool several = runs.size() > 1;
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>"
      << "Cairn accuracy report: "
      << HtmlEscape(several ? std::to_string(runs.size()) + " runs" : runs.front().name)
      << "</title>\n<style>" << kCss << "</style>\n</head>\n<body>\n"
      << "<h1>Cairn accuracy report</h1>\n"
      << "<p class=\"lead\">" << (several ? std::to_string(runs.size()) + " runs. " : std::string())
      << "Trajectory accuracy by the TUM RGB-D benchmark rules (ATE: evaluate_ate.py, RPE: "
         "evaluate_rpe.py); lengths in metres, angles in degrees.</p>\n";
  if (several) {
    out << "<h2>Runs</h2>\n";
    Table table = RunsTable(runs);
    // The run names link to their sections.
    out << "<table class=\"runs\">\n<tr>";
    for (std::size_t k = 0; k < table.header.size(); ++k)
      out << Cell("th", table.header[k], table.numeric[k]);
    out << "</tr>\n";
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      out << "<tr><td><a href=\"#run-" << r + 1 << "\">" << HtmlEscape(table.rows[r][0])
          << "</a></td>";
      for (std::size_t k = 1; k < table.rows[r].size(); ++k)
        out << Cell("td", table.rows[r][k], table.numeric[k]);
      out << "</tr>\n";
    }
    out << "</table>\n<p class=\"note\">" << HtmlEscape(table.note) << "</p>\n";
  }
  for (std::size_t k = 0; k < runs.size(); ++k) WriteRun(out, runs[k], k, several);
  out << "<p class=\"note\">Written by <code>cairn report</code>.</p>\n</body>\n</html>\n";
  return out.str();
}

}  // namespace cairn::evaluation
