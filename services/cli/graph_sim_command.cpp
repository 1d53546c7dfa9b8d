// cairn graph-sim --kind sphere|grid|manhattan --poses N -o FILE.g2o [--truth TRUTH.g2o]:
// writes a deterministic synthetic benchmark pose graph (synthetic_graph.h) in the g2o format.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <variant>

#include "cairn/datasets/synthetic_graph.h"
#include "cairn/graph/error.h"
#include "cairn/graph/g2o_io.h"
#include "cli/commands.h"

namespace cairn::cli {
namespace {

struct GraphSimArgs {
  std::string kind;
  std::size_t poses = 0;
  double noise_translation = SyntheticGraphOptions{}.noise_translation;
  double noise_rotation = SyntheticGraphOptions{}.noise_rotation;
  double loop_probability = SyntheticGraphOptions{}.loop_probability;
  std::uint64_t seed = SyntheticGraphOptions{}.seed;
  std::string output;
  std::string truth;
};

// A finite real number in [lo, hi] (CLI11's Range lets NaN through and prints DBL_MAX).
CLI::Validator FiniteIn(double lo, double hi, const std::string& description) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || value < lo ||
            value > hi) {
          std::ostringstream message;
          message << "Value " << text << " is not a finite number in [" << lo << ", ";
          if (std::isinf(hi)) {
            message << "inf)";
          } else {
            message << hi << "]";
          }
          return message.str();
        }
        return std::string();
      },
      description);
}

// Unsigned integers: CLI11 would wrap "-3" around to 2^64 - 3.
const CLI::Validator kNotNegative(
    [](std::string& text) -> std::string {
      return text.find('-') != std::string::npos ? "Value " + text + " is negative" : "";
    },
    "");

void RunGraphSim(const GraphSimArgs& args) {
  SyntheticGraphOptions options;
  options.kind = *SyntheticKindFromString(args.kind);  // --kind: IsMember
  options.poses = args.poses;
  options.noise_translation = args.noise_translation;
  options.noise_rotation = args.noise_rotation;
  options.loop_probability = args.loop_probability;
  options.seed = args.seed;
  std::string error;
  if (!options.IsValid(&error)) {
    // IsValid names the field first ("noise_translation must be ..."): name the option instead.
    std::replace(error.begin(), error.end(), '_', '-');
    throw InputError("--" + error);
  }

  const SyntheticGraph graph = GenerateSyntheticGraph(options);
  WriteG2o(args.output, graph.noisy);
  if (!args.truth.empty()) WriteG2o(args.truth, graph.truth);

  std::size_t odometry = 0, loops = 0;
  std::visit(
      [&](const auto& g) {
        for (const auto& c : g.constraints) {
          (c.kind == ConstraintKind::kOdometry ? odometry : loops) += 1;
        }
      },
      graph.noisy);
  std::cout << "graph-sim: " << ToString(options.kind) << " (" << Dimension(graph.noisy) << "D), "
            << options.poses << " poses, " << odometry + loops << " edges (" << odometry
            << " odometry, " << loops << " loop) -> " << args.output;
  if (!args.truth.empty()) std::cout << ", truth -> " << args.truth;
  std::cout << "\n";
}

}  // namespace

void AddGraphSimCommand(CLI::App& app) {
  auto args = std::make_shared<GraphSimArgs>();
  CLI::App* cmd = app.add_subcommand(
      "graph-sim",
      "Write a synthetic benchmark pose graph: noisy measurements, dead-reckoned initial values");
  cmd->add_option("--kind", args->kind,
                  "sphere (3D, rings on a sphere), grid (3D lattice walk) or manhattan (2D "
                  "Manhattan-world random walk)")
      ->required()
      ->check(CLI::IsMember({"sphere", "grid", "manhattan"}));
  cmd->add_option("--poses", args->poses, "Number of poses")
      ->required()
      ->check(kNotNegative)
      ->check(CLI::Range(std::size_t{2}, SyntheticGraphOptions::kMaxPoses));
  cmd->add_option("--noise-translation", args->noise_translation,
                  "Measurement noise std-dev per translation axis (metres; 0: exact)")
      ->check(FiniteIn(0.0, std::numeric_limits<double>::infinity(), "METRES >= 0"))
      ->capture_default_str();
  cmd->add_option("--noise-rotation", args->noise_rotation,
                  "Measurement noise std-dev per rotation axis (radians; 0: exact)")
      ->check(FiniteIn(0.0, std::numeric_limits<double>::infinity(), "RADIANS >= 0"))
      ->capture_default_str();
  cmd->add_option("--loop-probability", args->loop_probability,
                  "Probability that each candidate loop closure is kept")
      ->check(FiniteIn(0.0, 1.0, "in [0, 1]"))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Random seed (same seed and options: identical files)")
      ->check(kNotNegative)
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output, "Write the noisy graph here (.g2o)")->required();
  cmd->add_option("--truth", args->truth,
                  "Also write the ground truth (true poses, exact measurements) here (.g2o)");
  cmd->callback([args] { RunGraphSim(*args); });
}

}  // namespace cairn::cli
