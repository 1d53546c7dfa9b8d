// cairn-sensor: the subcommands that need OpenCV (synth, decode, odometry, landmarks) and the DDS
// nodes (node backend|frontend; the frontend node needs OpenCV).
// `cairn` runs this program for them (see main.cpp), so that the graph tools (optimize, eval,
// graph-sim, report) start without loading OpenCV's shared libraries (docs/programs.md).

#include "cairn/backend/linear_algebra_threads.h"
#include "cli/commands.h"
#include "cli/heap_pages.h"

int main(int argc, char** argv) {
  cairn::cli::PreferLargeHeapPages();
  cairn::StopIdleBlasThreads();  // BLAS runs on the solver's threads, one by default
  CLI::App app{"Cairn sensor tools (run as `cairn synth`, `cairn decode`)"};
  app.name("cairn");
  app.require_subcommand(1);
  cairn::cli::AddSynthCommand(app);
  cairn::cli::AddDecodeCommand(app);
  cairn::cli::AddOdometryCommand(app);
  cairn::cli::AddLandmarksCommand(app);
  cairn::cli::AddNodeCommand(app);
  cairn::cli::AddRunCommand(app);
  cairn::cli::AddDemoCommand(app);
  cairn::cli::AddLoopsCommand(app);
  return cairn::cli::ParseAndRun(app, argc, argv);
}
