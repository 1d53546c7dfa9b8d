#pragma once
// Terminal helpers shared by the subcommands: progress only when stderr is a terminal.

#include <cstddef>
#include <string>

namespace cairn::cli {

// True when standard error is an interactive terminal (progress lines are drawn only then).
bool StderrIsTerminal();

// Overwrites the current terminal line with `text` (no newline); a no-op when not a terminal.
void ProgressLine(const std::string& text);
// "label [#########.....................] done/total": a 30-character bar (empty when total is 0).
std::string ProgressBar(const std::string& label, std::size_t done, std::size_t total);
// Ends a progress line started with ProgressLine (prints a newline if one was drawn).
void EndProgress();

}  // namespace cairn::cli
