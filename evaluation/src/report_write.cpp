// WriteReportFiles (report_render.h): the two report files of `cairn report`, `cairn run` and
// `cairn demo`.

#include <filesystem>
#include <fstream>

#include "cairn/evaluation/report_render.h"
#include "cairn/graph/error.h"

namespace cairn::evaluation {
namespace {

namespace fs = std::filesystem;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream file(path);
  if (!file) throw InputError("cannot write '" + path + "'");
  file << text;
  file.flush();
  if (!file) throw InputError("error while writing '" + path + "'");
}

}  // namespace

std::string WriteReportFiles(const std::vector<RunData>& runs, const std::string& html_path) {
  const fs::path html(html_path);
  fs::path md = html;
  md.replace_extension(".md");
  if (md == html) throw InputError(html_path + ": give a .html file name for the report");
  if (html.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(html.parent_path(), ec);
    if (ec) throw InputError("cannot create " + html.parent_path().string());
  }
  WriteText(html.string(), RenderHtmlReport(runs));
  WriteText(md.string(), RenderMarkdownReport(runs));
  return md.string();
}

}  // namespace cairn::evaluation
