// cairn node backend [--config FILE] [--domain N] [--store FILE] [--robot N]: runs the backend node
// (nodes/backend_node.h) as its own process until SIGINT or SIGTERM, then shuts down cleanly
// (participant deleted, store checkpointed and closed) with exit code 0. A status line is drawn on
// a terminal; nothing is printed in a pipe (errors go to stderr).
//
// `cairn node frontend` is added by AddNodeFrontendCommand (node_frontend_command.cpp).

#include <chrono>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "cairn/dds/records.h"
#include "cairn/nodes/backend_node.h"
#include "cli/commands.h"
#include "cli/shutdown_signals.h"
#include "cli/terminal.h"

namespace cairn::cli {
namespace {

struct BackendArgs {
  std::string config;
  std::optional<std::uint32_t> domain;
  std::optional<std::string> store;
  std::optional<RobotId> robot;
};

std::string StatusLine(const nodes::BackendNode& node, const dds::NodeStatusRecord& s) {
  const GraphServiceStatus status = node.Status();
  std::ostringstream line;
  line << "backend [" << dds::ToString(s.health) << "] " << status.keyframes << " keyframes  "
       << status.constraints << " constraints  revision " << status.revision << "  received "
       << s.received << "  rejected " << s.rejected << "  duplicates " << s.duplicates << "  gaps "
       << s.gaps;
  if (!s.last_error.empty()) line << "  last error: " << s.last_error;
  return line.str();
}

void RunBackend(const BackendArgs& args) {
  nodes::BackendNodeOptions options;
  if (!args.config.empty()) options = nodes::ReadBackendNodeOptions(args.config);
  if (args.domain) options.node.domain = *args.domain;
  if (args.store) options.service.store_file = *args.store;
  if (args.robot) options.node.robot = *args.robot;

  ShutdownSignals signals;
  nodes::BackendNode node(options);
  signals.OnSignal([&node] { node.Wake(); });
  const bool draw = StderrIsTerminal();
  auto last_draw = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  node.Run(signals.stop(), [&](const nodes::SpinReport&) {
    const auto now = std::chrono::steady_clock::now();
    if (!draw || now - last_draw < std::chrono::milliseconds(250)) return;
    last_draw = now;
    ProgressLine(StatusLine(node, node.LastStatus()));
  });
  signals.ClearCallback();
  if (draw) {
    ProgressLine(StatusLine(node, node.LastStatus()));
    EndProgress();
  }
}

void AddNodeBackendCommand(CLI::App& node) {
  auto args = std::make_shared<BackendArgs>();
  CLI::App* cmd = node.add_subcommand(
      "backend",
      "Backend node: keyframes and constraints in, optimised poses and status out, durable store");
  cmd->add_option("--config", args->config, "Node configuration (JSON; see nodes/node_config.h)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--domain", args->domain, "DDS domain id (overrides the configuration)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--store", args->store,
                  "SQLite graph store; reloaded on start (default: in memory only)");
  cmd->add_option("--robot", args->robot,
                  "Robot id of this node (the backend serves every robot's graph; kept so that "
                  "one configuration serves all nodes)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] { RunBackend(*args); });
}

}  // namespace

void AddNodeCommand(CLI::App& app) {
  CLI::App* node = app.add_subcommand("node", "Run one Cairn DDS node as its own process");
  node->require_subcommand(1);
  AddNodeBackendCommand(*node);
  AddNodeFrontendCommand(*node);
}

}  // namespace cairn::cli
