// cairn: the command-line entry point. Subcommands are in *_command.cpp beside this file. The
// sensor subcommands (which need OpenCV) live in the program cairn-sensor beside this one, run
// through exec, so the graph tools start without loading OpenCV (docs/programs.md).

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "cairn/backend/linear_algebra_threads.h"
#include "cli/commands.h"
#include "cli/heap_pages.h"

namespace {

constexpr const char* kSensorCommands[] = {"synth", "decode", "odometry", "landmarks",
                                           "node",  "run",    "demo",     "loops"};

bool IsSensorCommand(const char* name) {
  for (const char* command : kSensorCommands)
    if (std::strcmp(name, command) == 0) return true;
  return false;
}

// Replaces this process with cairn-sensor (beside this executable); returns only on failure.
int RunSensorProgram(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path sensor =
      (ec ? std::filesystem::path(argv[0]) : self).parent_path() / "cairn-sensor";
  ::execv(sensor.c_str(), argv);
  std::cerr << "cairn: error: cannot run " << sensor.string() << " for '" << argv[1]
            << "': " << std::strerror(errno) << "\n";
  return 127;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && IsSensorCommand(argv[1])) return RunSensorProgram(argv);
  cairn::cli::PreferLargeHeapPages();
  cairn::StopIdleBlasThreads();  // BLAS runs on the solver's threads, one by default

  CLI::App app{
      "Cairn: factor-graph SLAM backend (pose-graph optimisation, evaluation, simulation)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cairn 0.1.0");
  cairn::cli::AddOptimizeCommand(app);
  cairn::cli::AddGraphSimCommand(app);
  cairn::cli::AddEvalCommand(app);
  cairn::cli::AddGraphDemoCommand(app);
  cairn::cli::AddReportCommand(app);
  // Listed for --help; `cairn synth ...` runs cairn-sensor before parsing gets here.
  app.add_subcommand("synth", "Synthetic rubble RGB-D sequences (run `cairn synth --help`)");
  app.add_subcommand("decode", "Decode a fringe sequence into depth (run `cairn decode --help`)");
  app.add_subcommand("odometry",
                     "Visual odometry over a TUM RGB-D folder (run `cairn odometry --help`)");
  app.add_subcommand("landmarks",
                     "Draw a frame's landmark clusters and matches (run `cairn landmarks --help`)");
  app.add_subcommand("node", "Run one DDS node: backend or frontend (run `cairn node --help`)");
  app.add_subcommand("run",
                     "Frontend and backend nodes in one process over DDS (run `cairn run --help`)");
  app.add_subcommand("demo",
                     "End-to-end demo: synthetic loop -> nodes over DDS -> trajectory, map, report "
                     "(run `cairn demo --help`)");
  app.add_subcommand("loops", "Loop closure: `cairn loops eval` (run `cairn loops --help`)");
  return cairn::cli::ParseAndRun(app, argc, argv);
}
