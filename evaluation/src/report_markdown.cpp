// The Markdown file of `cairn report` (report_render.h): the HTML page's tables, without plots.

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "cairn/evaluation/report_render.h"
#include "cairn/evaluation/svg_plot.h"

namespace cairn::evaluation {
namespace {

void WriteTable(std::ostringstream& out, const Table& table) {
  auto numeric = [&](std::size_t k) { return k < table.numeric.size() && table.numeric[k]; };
  out << "|";
  for (const std::string& h : table.header) out << " " << MarkdownEscape(h) << " |";
  out << "\n|";
  for (std::size_t k = 0; k < table.header.size(); ++k) out << (numeric(k) ? " ---: |" : " --- |");
  out << "\n";
  for (const std::vector<std::string>& row : table.rows) {
    out << "|";
    for (const std::string& cell : row) out << " " << MarkdownEscape(cell) << " |";
    out << "\n";
  }
  out << "\n";
  if (!table.note.empty()) out << "*" << MarkdownEscape(table.note) << "*\n\n";
}

void WriteRun(std::ostringstream& out, const RunData& run, std::size_t index, bool several) {
  out << "## " << (several ? "Run " + std::to_string(index + 1) + ": " : std::string("Run: "))
      << MarkdownEscape(run.name) << "\n\n"
      << "Folder " << MarkdownEscape(run.dir) << ": " << run.estimate.size()
      << " estimated poses against " << run.groundtruth.size() << " ground-truth poses.\n\n";

  out << "### Files\n\n";
  WriteTable(out, FilesTable(run));
  for (const std::string& note : run.notes) out << "- " << MarkdownEscape(note) << "\n";
  if (!run.notes.empty()) out << "\n";

  out << "### Absolute trajectory error (ATE)\n\n";
  WriteTable(out, AteTable(run));

  out << "### Relative pose error (RPE)\n\n";
  if (run.rpe) {
    WriteTable(out, RpeTable(run));
  } else {
    out << "Not computed (" << MarkdownEscape(run.rpe_description) << "); see the notes above.\n\n";
  }

  out << "### Per-stage timing\n\n";
  if (StageTimes(run).empty()) {
    out << "No stage\\_ms\\_per\\_frame (stats.json " << (run.stats ? "has none" : "not present")
        << ").\n\n";
  } else {
    WriteTable(out, StageTable(run));
  }

  out << "### Frontend statistics\n\n";
  if (!run.stats) {
    out << "No stats.json in the run folder.\n\n";
  } else {
    WriteTable(out, FrontendTable(run));
    const Table fallbacks = FallbackTable(run);
    if (!fallbacks.rows.empty()) {
      out << "Frames that fell back:\n\n";
      WriteTable(out, fallbacks);
    }
  }

  if (run.summary) {
    out << "### Run summary (summary.json)\n\n";
    WriteTable(out, SummaryTable(run));
  }
}

}  // namespace

std::string MarkdownEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (AppendMarkupEntity(c, out)) continue;
    switch (c) {
      case '|':
      case '\\':
      case '`':
      case '*':
      case '_':
      case '[':
      case ']':
        out += '\\';
        out += c;
        break;
      case '\n':
      case '\r':
      case '\t':
        out += ' ';
        break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20) out += c;
    }
  }
  return out;
}

std::string RenderMarkdownReport(const std::vector<RunData>& runs) {
  const bool several = runs.size() > 1;
  std::ostringstream out;
  out << "# Cairn accuracy report\n\n"
      << (several ? std::to_string(runs.size()) + " runs. " : std::string())
      << "Trajectory accuracy by the TUM RGB-D benchmark rules (ATE: evaluate\\_ate.py, RPE: "
         "evaluate\\_rpe.py); lengths in metres, angles in degrees. The plots (trajectory over "
         "ground truth, error over time, stage timing) are in the HTML report beside this "
         "file.\n\n";
  if (several) {
    out << "## Runs\n\n";
    WriteTable(out, RunsTable(runs));
  }
  for (std::size_t k = 0; k < runs.size(); ++k) WriteRun(out, runs[k], k, several);
  return out.str();
}

}  // namespace cairn::evaluation
