// cairn node frontend [--config FILE] [--domain N] [--robot N] (--tum DIR | --topic):
// the frontend node as its own process (services/nodes/frontend_node.h). With --tum it runs over
// the folder's frames, waits for the backend to acknowledge everything it published, and exits;
// with --topic it processes rt/cairn/rgbd until SIGINT / SIGTERM.

#include <chrono>
#include <iostream>
#include <memory>

#include "cairn/frontend/tum_rgbd_source.h"
#include "cairn/graph/error.h"
#include "cairn/nodes/frontend_node.h"
#include "cli/commands.h"
#include "cli/shutdown_signals.h"

namespace cairn::cli {
namespace {

struct NodeFrontendArgs {
  std::string config;
  std::optional<std::uint32_t> domain;
  std::optional<RobotId> robot;
  std::string tum;
  bool topic = false;
  std::size_t max_frames = 0;
  double ack_timeout_s = 60;
  bool quiet = false;
};

void RunNodeFrontend(const NodeFrontendArgs& args) {
  nodes::FrontendNodeOptions options;
  if (!args.config.empty()) options = nodes::ReadFrontendNodeOptions(args.config);
  if (args.domain) options.node.domain = *args.domain;
  if (args.robot) options.node.robot = *args.robot;
  options.progress = options.progress && !args.quiet;

  std::optional<TumRgbdSource> source;
  if (!args.tum.empty()) source.emplace(args.tum);
  ShutdownSignals signals;  // before the participant, so a signal during start-up is seen
  const std::atomic<bool>& stop = signals.stop();
  nodes::FrontendNode node(options);
  const std::size_t frames =
      source ? node.Run(*source, stop, {}, args.max_frames) : node.RunOnTopic(stop);
  bool acknowledged = true;
  if (!stop.load()) {
    acknowledged = node.WaitForAcknowledgement(
        std::chrono::milliseconds(static_cast<long long>(1000 * args.ack_timeout_s)));
  }
  if (!args.quiet) {
    std::cout << "node frontend: robot " << options.node.robot << ", " << frames << " frames, "
              << node.odometry().Keyframes().size() << " keyframes, published "
              << node.LastKeyframeSequence() << " keyframes and " << node.LastConstraintSequence()
              << " constraints"
              << (stop.load()    ? " (stopped)"
                  : acknowledged ? ", all acknowledged"
                                 : "")
              << "\n";
  }
  if (!acknowledged)
    throw InputError("node frontend: the backend did not acknowledge everything within " +
                     std::to_string(args.ack_timeout_s) + " s");
}

}  // namespace

void AddNodeFrontendCommand(CLI::App& node) {
  auto args = std::make_shared<NodeFrontendArgs>();
  CLI::App* cmd = node.add_subcommand(
      "frontend",
      "The frontend node: visual odometry on a TUM folder or rt/cairn/rgbd; publishes keyframes "
      "and constraints");
  cmd->add_option("--config", args->config, "Node configuration file (JSON; node_config.h)");
  cmd->add_option("--domain", args->domain, "DDS domain id (overrides the configuration)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--robot", args->robot, "Robot id (overrides the configuration)")
      ->check(CLI::NonNegativeNumber);
  auto* tum = cmd->add_option("--tum", args->tum, "TUM-layout folder to run over, then exit");
  auto* topic =
      cmd->add_flag("--topic", args->topic, "Subscribe to rt/cairn/rgbd until SIGINT / SIGTERM");
  tum->excludes(topic);
  cmd->add_option("--max-frames", args->max_frames, "--tum: stop after N frames (0 = all)");
  cmd->add_option("--ack-timeout", args->ack_timeout_s,
                  "Seconds to wait at the end for the backend's acknowledgement")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", args->quiet, "No progress and no summary");
  cmd->callback([args, tum, topic] {
    if (tum->count() == 0 && topic->count() == 0)
      throw InputError("node frontend: give --tum DIR or --topic");
    RunNodeFrontend(*args);
  });
}

}  // namespace cairn::cli
