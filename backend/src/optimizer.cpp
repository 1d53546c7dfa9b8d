#include "cairn/backend/optimizer.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include "cairn/backend/initialization.h"
#include "cairn/backend/linear_algebra_threads.h"
#include "cairn/graph/error.h"
#include "optimize_steps.h"
#include "pose_problem.h"
#include "solver_settings.h"

namespace cairn {
namespace internal {

template <class PoseT>
void ValidateGraph(const BasicPoseGraph<PoseT>& graph) {
  for (const auto& [id, pose] : graph.vertices)
    if (!PoseParameters<PoseT>::AllFinite(pose))
      throw InputError("vertex " + std::to_string(id) + " has a non-finite pose");
  for (std::size_t k = 0; k < graph.constraints.size(); ++k) {
    const auto& c = graph.constraints[k];
    auto name = [&] {
      return "constraint " + std::to_string(k) + " (" + std::to_string(c.from) + " -> " +
             std::to_string(c.to) + ")";
    };
    if (!graph.HasVertex(c.from) || !graph.HasVertex(c.to))
      throw InputError(name() + " refers to a missing vertex");
    if (c.from == c.to) throw InputError(name() + " connects a vertex to itself");
    if (!PoseParameters<PoseT>::AllFinite(c.T_from_to))
      throw InputError(name() + " has a non-finite measurement");
    if (!c.information.allFinite()) throw InputError(name() + " has non-finite information");
  }
}
template void ValidateGraph(const PoseGraph3&);
template void ValidateGraph(const PoseGraph2&);

template <class PoseT>
void RunInitialization(BasicPoseGraph<PoseT>& graph, const OptimizerOptions& options,
                       const std::set<VertexId>& gauge, OptimizationSummary& summary) {
  const auto start = std::chrono::steady_clock::now();
  switch (options.initialization) {
    case Initialization::kChordal:
      InitializeChordal(graph, gauge);
      break;
    case Initialization::kOdometry:
      InitializeFromSpanningTree(graph, gauge);
      break;
    case Initialization::kNone:
      break;
  }
  summary.init_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
template void RunInitialization(PoseGraph3&, const OptimizerOptions&, const std::set<VertexId>&,
                                OptimizationSummary&);
template void RunInitialization(PoseGraph2&, const OptimizerOptions&, const std::set<VertexId>&,
                                OptimizationSummary&);

}  // namespace internal

namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

class ProgressCallback : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(const std::function<void(const IterationReport&)>& f) : f_(f) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    IterationReport r;
    r.iteration = s.iteration;
    r.objective = 2.0 * s.cost;
    r.gradient_max_norm = s.gradient_max_norm;
    r.step_norm = s.step_norm;
    r.seconds = s.cumulative_time_in_seconds;
    f_(r);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(const IterationReport&)>& f_;
};

// The Ceres path of Optimize, from the input objective on (see OptimizeWithSparseLm).
template <class PoseT>
void OptimizeWithCeres(BasicPoseGraph<PoseT>& graph, const OptimizerOptions& options,
                       const std::set<VertexId>& gauge, OptimizationSummary& summary) {
  // The cost functions are built once, at the input values; initialisation then only moves poses.
  internal::PoseProblemData<PoseT> data(options.objective, options.loss_by_kind);
  internal::LoadGraph(graph, data);
  summary.information_repaired = data.information_repaired();
  summary.input_objective = data.Objective();

  internal::RunInitialization(graph, options, gauge, summary);

  const auto solve_start = Clock::now();
  if (options.initialization != Initialization::kNone)
    for (const auto& [id, pose] : graph.vertices) data.SetPose(id, pose);
  summary.initial_objective = data.Objective();

  ceres::Problem problem(data.ProblemOptions());
  data.AddAllResidualsTo(problem);
  for (VertexId id : gauge)
    if (problem.HasParameterBlock(data.Block(id)))
      problem.SetParameterBlockConstant(data.Block(id));

  ceres::Solver::Options solver_options = internal::MakeSolverOptions(options);
  ProgressCallback callback(options.on_iteration);
  if (options.on_iteration) {
    solver_options.callbacks.push_back(&callback);
    solver_options.update_state_every_iteration = false;
  }
  ceres::Solver::Summary ceres_summary;
  if (problem.NumResidualBlocks() > 0) {
    ceres::Solve(solver_options, &problem, &ceres_summary);
    summary.iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
    summary.termination = internal::TerminationOf(ceres_summary.termination_type);
    summary.message = ceres_summary.message;
    summary.usable = ceres_summary.IsSolutionUsable();
    summary.solver_report = ceres_summary.FullReport();
  } else {
    summary.termination = OptimizationTermination::kConvergence;
    summary.message = "no constraints to optimise";
    summary.usable = true;
  }
  for (auto& [id, pose] : graph.vertices) pose = data.Pose(id);
  summary.final_objective = data.Objective();
  summary.solve_seconds = SecondsSince(solve_start);
}

template <class PoseT>
OptimizationSummary OptimizeImpl(BasicPoseGraph<PoseT>& graph, const OptimizerOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("optimizer options: " + error);
  constexpr int kDimension = PoseT::kDimension;
  if (options.solver == SolverEngine::kSparseLm && !SparseLmApplies(kDimension, options))
    throw InputError(
        "optimizer options: the sparse-lm solver handles 2D graphs with the default or g2o "
        "objective and no robust loss (use solver auto or ceres)");
  internal::ValidateGraph(graph);
  const ScopedLinearAlgebraThreads linear_algebra_threads(options.num_threads);

  OptimizationSummary summary;
  summary.objective_kind = options.objective;
  summary.initialization = options.initialization;
  summary.solver = ResolveSolverEngine(kDimension, options);
  summary.poses = graph.NumVertices();
  summary.edges = graph.NumConstraints();
  const std::set<VertexId> gauge = GaugeVertices(graph);
  summary.fixed_poses = gauge.size();
  if constexpr (kDimension == 2) {
    if (summary.solver == SolverEngine::kSparseLm) {
      internal::OptimizeWithSparseLm(graph, options, gauge, summary);
      return summary;
    }
  }
  OptimizeWithCeres(graph, options, gauge, summary);
  return summary;
}

}  // namespace

double DefaultFunctionTolerance(ObjectiveKind objective) {
  return objective == ObjectiveKind::kSeSync ? 1e-9 : 1e-6;
}

bool SparseLmApplies(int dimension, const OptimizerOptions& options) {
  if (dimension != 2 || options.objective == ObjectiveKind::kSeSync) return false;
  for (const auto& loss : options.loss_by_kind)
    if (loss.type != RobustLoss::Type::kNone) return false;
  return true;
}

SolverEngine ResolveSolverEngine(int dimension, const OptimizerOptions& options) {
  if (options.solver != SolverEngine::kAuto) return options.solver;
  return SparseLmApplies(dimension, options) ? SolverEngine::kSparseLm : SolverEngine::kCeres;
}

bool OptimizerOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (num_threads < 1) return fail("num_threads must be >= 1");
  if (function_tolerance && !(*function_tolerance >= 0.0))
    return fail("function_tolerance must be >= 0");
  if (!(initial_trust_region_radius > 0.0)) return fail("initial_trust_region_radius must be > 0");
  if (!(gradient_tolerance >= 0.0)) return fail("gradient_tolerance must be >= 0");
  if (!(parameter_tolerance >= 0.0)) return fail("parameter_tolerance must be >= 0");
  for (const auto& loss : loss_by_kind)
    if (loss.type != RobustLoss::Type::kNone && !(loss.scale > 0.0))
      return fail("robust loss scale must be > 0");
  return true;
}

std::string OptimizationSummary::BriefReport() const {
  std::ostringstream out;
  out << "objective " << ToString(objective_kind) << ": " << initial_objective << " -> "
      << final_objective << " in " << iterations << " iterations (" << ToString(termination) << ", "
      << ToString(solver) << "), init " << ToString(initialization) << " " << init_seconds
      << " s, solve " << solve_seconds << " s, " << poses << " poses, " << edges << " edges";
  return out.str();
}

OptimizationSummary Optimize(PoseGraph3& graph, const OptimizerOptions& options) {
  return OptimizeImpl(graph, options);
}
OptimizationSummary Optimize(PoseGraph2& graph, const OptimizerOptions& options) {
  return OptimizeImpl(graph, options);
}
OptimizationSummary Optimize(AnyPoseGraph& graph, const OptimizerOptions& options) {
  return std::visit([&](auto& g) { return Optimize(g, options); }, graph);
}

template <class PoseT>
static double EvaluateObjectiveImpl(const BasicPoseGraph<PoseT>& graph, ObjectiveKind kind) {
  for (std::size_t k = 0; k < graph.constraints.size(); ++k) {
    const auto& c = graph.constraints[k];
    if (!graph.HasVertex(c.from) || !graph.HasVertex(c.to))
      throw InputError("constraint " + std::to_string(k) + " refers to a missing vertex");
  }
  internal::PoseProblemData<PoseT> data(kind, {});
  internal::LoadGraph(graph, data);
  return data.Objective();
}

double EvaluateObjective(const PoseGraph3& graph, ObjectiveKind kind) {
  return EvaluateObjectiveImpl(graph, kind);
}
double EvaluateObjective(const PoseGraph2& graph, ObjectiveKind kind) {
  return EvaluateObjectiveImpl(graph, kind);
}

}  // namespace cairn
