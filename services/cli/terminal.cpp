#include "cli/terminal.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace cairn::cli {
namespace {
bool g_progress_drawn = false;
}

bool StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

void ProgressLine(const std::string& text) {
  if (!StderrIsTerminal()) return;
  std::fprintf(stderr, "\r\033[2K%s", text.c_str());
  std::fflush(stderr);
  g_progress_drawn = true;
}

std::string ProgressBar(const std::string& label, std::size_t done, std::size_t total) {
  const std::size_t width = 30;
  const std::size_t filled = total > 0 ? std::min(width, width * done / total) : 0;
  return label + " [" + std::string(filled, '#') + std::string(width - filled, '.') + "] " +
         std::to_string(done) + "/" + std::to_string(total);
}

void EndProgress() {
  if (!g_progress_drawn) return;
  std::fputc('\n', stderr);
  g_progress_drawn = false;
}

}  // namespace cairn::cli
