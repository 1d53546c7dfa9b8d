#pragma once
// `cairn report`'s two outputs for one or more loaded runs (report_model.h). With several runs a
// table across the runs comes first, then one section per run.
//
// The HTML page is self-contained: inline CSS and SVG, no scripts, fonts, images or links to
// other files. The Markdown file has the same tables (no plots). Every string that comes from a
// file or a path is escaped for its format.

#include <string>
#include <vector>

#include "cairn/evaluation/report_model.h"

namespace cairn::evaluation {

// report_html.cpp
std::string RenderHtmlReport(const std::vector<RunData>& runs);

// report_markdown.cpp
std::string RenderMarkdownReport(const std::vector<RunData>& runs);

// report_write.cpp: writes RenderHtmlReport(runs) to `html_path` and RenderMarkdownReport(runs)
// beside it (the same name with .md), creating the parent folder. Returns the Markdown file's
// path. Throws InputError naming the file when a path cannot be created or written, or when
// `html_path` does not end in .html (the Markdown file would replace it).
std::string WriteReportFiles(const std::vector<RunData>& runs, const std::string& html_path);

// Text for an HTML element or attribute: & < > " ' become entities, control characters go.
std::string HtmlEscape(const std::string& text);

// Text for a Markdown table cell or line: HTML-escaped, and | \ ` * _ [ ] escaped so that they
// show as written; line breaks become spaces.
std::string MarkdownEscape(const std::string& text);

}  // namespace cairn::evaluation
