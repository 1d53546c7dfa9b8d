#pragma once
// The subcommands of the `cairn` program. Each lives in its own file and adds itself to the app;
// parsing happens in main(). A command's callback throws on bad input; main() prints the message
// and returns a non-zero exit code.

#include <CLI/CLI.hpp>

namespace cairn::cli {

// Parses argv into `app` and runs the chosen subcommand; prints errors ("cairn: error: ...") and
// returns the process exit code (run_app.cpp).
int ParseAndRun(CLI::App& app, int argc, char** argv);

void AddOptimizeCommand(CLI::App& app);   // optimize_command.cpp
void AddGraphSimCommand(CLI::App& app);   // graph_sim_command.cpp
void AddEvalCommand(CLI::App& app);       // eval_command.cpp  (eval ate, eval rpe)
void AddGraphDemoCommand(CLI::App& app);  // demo_command.cpp (graph-demo: pose-graph optimisation)
void AddReportCommand(CLI::App& app);     // report_command.cpp (accuracy report of run folders)
// In the cairn-sensor program (sensor_main.cpp), which links OpenCV:
void AddSynthCommand(CLI::App& app);          // synth_command.cpp   (synthetic rubble sequences)
void AddDecodeCommand(CLI::App& app);         // decode_command.cpp  (fringe sequences -> depth)
void AddOdometryCommand(CLI::App& app);       // odometry_command.cpp (frontend over a TUM folder)
void AddLandmarksCommand(CLI::App& app);      // landmarks_command.cpp (draws clusters and matches)
void AddNodeCommand(CLI::App& app);           // node_command.cpp (cairn node backend|frontend)
void AddNodeFrontendCommand(CLI::App& node);  // node_frontend_command.cpp (`node frontend`)
void AddRunCommand(CLI::App& app);            // run_command.cpp (both nodes in one process)
void AddDemoCommand(CLI::App& app);           // demo_pipeline_command.cpp (the end-to-end demo)
void AddLoopsCommand(CLI::App& app);          // loops_command.cpp (cairn loops eval)

}  // namespace cairn::cli
