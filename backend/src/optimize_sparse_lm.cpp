// Optimize's sparse Levenberg-Marquardt path: the graph laid out as slots (vertices in id order,
// [x, y, theta] each) and edges with their square-root information, then sparse_lm_2d.h.

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "optimize_steps.h"
#include "sparse_lm_2d.h"
#include "sqrt_information.h"

namespace cairn::internal {
namespace {

double Objective(const std::vector<double>& poses, const std::vector<Se2Edge>& edges) {
  double total = 0.0;
  for (const Se2Edge& e : edges) {
    double r[3];
    e.error.Evaluate(&poses[3 * e.slot_i], &poses[3 * e.slot_j], r, nullptr, nullptr);
    total += r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  }
  return total;
}

void ReadPoses(const PoseGraph2& graph, std::vector<double>& poses) {
  std::size_t s = 0;
  for (const auto& [id, pose] : graph.vertices) {
    poses[3 * s] = pose.translation.x();
    poses[3 * s + 1] = pose.translation.y();
    poses[3 * s + 2] = pose.theta;
    ++s;
  }
}

}  // namespace

void OptimizeWithSparseLm(PoseGraph2& graph, const OptimizerOptions& options,
                          const std::set<VertexId>& gauge, OptimizationSummary& summary) {
  using Clock = std::chrono::steady_clock;
  // Slots in id order; ids are usually 0..n-1, else found by bisection.
  std::vector<VertexId> ids;
  ids.reserve(graph.vertices.size());
  for (const auto& entry : graph.vertices) ids.push_back(entry.first);
  const bool contiguous =
      ids.empty() || ids.back() - ids.front() + 1 == static_cast<VertexId>(ids.size());
  auto slot = [&](VertexId id) {
    if (contiguous) return static_cast<int>(id - ids.front());
    return static_cast<int>(std::lower_bound(ids.begin(), ids.end(), id) - ids.begin());
  };
  std::vector<Se2Edge> edges;
  edges.reserve(graph.constraints.size());
  for (const auto& c : graph.constraints) {
    const auto sqrt_info = ComputeSqrtInformation<3>(c.information);
    if (sqrt_info.repaired) ++summary.information_repaired;
    edges.push_back(
        Se2Edge{slot(c.from), slot(c.to), RelativePose2Error(c.T_from_to, sqrt_info.U)});
  }
  std::vector<double> poses(3 * ids.size());
  ReadPoses(graph, poses);
  summary.input_objective = Objective(poses, edges);

  RunInitialization(graph, options, gauge, summary);

  const auto solve_start = Clock::now();
  if (options.initialization != Initialization::kNone) ReadPoses(graph, poses);
  summary.initial_objective = Objective(poses, edges);
  std::vector<char> fixed(ids.size(), 0);
  for (VertexId id : gauge) fixed[slot(id)] = 1;

  if (edges.empty()) {
    summary.termination = OptimizationTermination::kConvergence;
    summary.message = "no constraints to optimise";
    summary.usable = true;
  } else {
    SparseLmOptions lm;
    lm.max_iterations = options.max_iterations;
    lm.initial_trust_region_radius = options.initial_trust_region_radius;
    lm.function_tolerance =
        options.function_tolerance.value_or(DefaultFunctionTolerance(options.objective));
    lm.gradient_tolerance = options.gradient_tolerance;
    lm.parameter_tolerance = options.parameter_tolerance;
    lm.on_iteration = options.on_iteration;
    const SparseLmResult result = MinimizeSparseLm2d(poses, fixed, edges, lm);
    summary.iterations = result.iterations;
    summary.termination = result.termination;
    summary.message = result.message;
    summary.usable = result.usable;
    summary.solver_report = result.report;
  }
  std::size_t s = 0;
  for (auto& [id, pose] : graph.vertices) {
    if (!fixed[s]) pose = Pose2(poses[3 * s], poses[3 * s + 1], poses[3 * s + 2]);
    ++s;
  }
  ReadPoses(graph, poses);
  summary.final_objective = Objective(poses, edges);
  summary.solve_seconds = std::chrono::duration<double>(Clock::now() - solve_start).count();
}

}  // namespace cairn::internal
