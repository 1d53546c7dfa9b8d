#pragma once
// Batch pose-graph optimisation by Levenberg-Marquardt, for SE(3) and natively for SE(2) graphs.
// Two engines: Ceres (SPARSE_NORMAL_CHOLESKY with SuiteSparse), which handles every case, and a
// dedicated block-sparse Levenberg-Marquardt for 2D graphs under the default (= g2o) objective
// without robust losses, which reproduces Ceres' iterations (same residuals, damping, step
// acceptance and convergence tests) without its per-problem set-up.

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>

#include "cairn/backend/objective.h"
#include "cairn/graph/pose_graph.h"

namespace cairn {

enum class Initialization {
  kChordal,   // Carlone et al. ICRA 2015: relaxed linear rotations projected to SO(d), then
              // linear translations (default)
  kOdometry,  // compose constraints along a spanning tree from the gauge vertex
  kNone,      // start from the graph's vertex values
};
const char* ToString(Initialization init);
std::optional<Initialization> InitializationFromString(const std::string& text);

// A robust loss on the weighted residual of an edge: rho(s) with s = |r|^2, scale in the same
// units as |r| (so a Huber scale of 1 means "one standard deviation").
struct RobustLoss {
  enum class Type { kNone, kHuber, kCauchy };
  Type type = Type::kNone;
  double scale = 1.0;
};
std::optional<RobustLoss> RobustLossFromString(const std::string& text);  // "none", "huber:2.5"
std::string ToString(const RobustLoss& loss);

// The engine that runs Levenberg-Marquardt.
enum class SolverEngine {
  kAuto,      // kSparseLm where it applies (SparseLmApplies), kCeres otherwise
  kCeres,     // Ceres' trust-region minimiser: every dimension, objective and loss
  kSparseLm,  // sparse_lm_2d.h: 2D, objective default or g2o, no robust loss
};
const char* ToString(SolverEngine engine);
std::optional<SolverEngine> SolverEngineFromString(const std::string& text);  // "auto", ...

// One line of solver progress, for a terminal.
struct IterationReport {
  int iteration = 0;
  double objective = 0.0;  // sum of squared (robustified) residuals, no 1/2
  double gradient_max_norm = 0.0;
  double step_norm = 0.0;
  double seconds = 0.0;  // since the start of the solve
};

struct OptimizerOptions {
  ObjectiveKind objective = ObjectiveKind::kDefault;
  Initialization initialization = Initialization::kChordal;

  // Levenberg-Marquardt iterations at most.
  int max_iterations = 500;
  // Initial trust-region radius of Levenberg-Marquardt (the inverse of the initial damping). Large:
  // the first steps are Gauss-Newton steps, which from a chordal initialisation converge in a
  // handful of iterations (2-4 on the standard benchmarks instead of 8-21 with Ceres' 1e4); LM
  // shrinks the region as soon as a step fails.
  double initial_trust_region_radius = 1e10;
  // Threads for Ceres' Jacobian evaluation and linear algebra (sparse-lm: single-threaded).
  int num_threads = 1;
  // Ceres convergence tolerances: relative decrease of the cost, max-norm of the projected
  // gradient, relative step size. Unset function_tolerance means the objective's own default
  // (DefaultFunctionTolerance): 1e-6 for kDefault and kG2o, where Gauss-Newton-like steps from a
  // chordal start converge in 2-3 iterations and the last one changes the objective by < 1e-6;
  // 1e-9 for kSeSync, whose chordal objective LM approaches slowly (tens of small steps), so a
  // looser tolerance stops a few 1e-6 short of SE-Sync's f*.
  std::optional<double> function_tolerance;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;

  // Robust loss per constraint kind, indexed by ConstraintKind (odometry, loop, prior).
  std::array<RobustLoss, 3> loss_by_kind{};

  // Which engine runs the solve. kSparseLm on a graph it does not handle is an InputError.
  SolverEngine solver = SolverEngine::kAuto;

  // Called after every iteration (from the solving thread); may be empty.
  std::function<void(const IterationReport&)> on_iteration;

  // False, with a reason, when a setting is out of range.
  bool IsValid(std::string* error) const;
};

double DefaultFunctionTolerance(ObjectiveKind objective);

// True when the sparse Levenberg-Marquardt engine handles a graph of this dimension (2 or 3)
// under these options: 2D, objective kDefault or kG2o (identical in 2D), no robust loss.
bool SparseLmApplies(int dimension, const OptimizerOptions& options);
// The engine Optimize runs for a graph of this dimension: options.solver, with kAuto resolved.
SolverEngine ResolveSolverEngine(int dimension, const OptimizerOptions& options);

// Why a solve stopped: Ceres' TerminationType, and kNothingToDo for an update with no free pose.
enum class OptimizationTermination {
  kConvergence,    // a tolerance was met
  kNoConvergence,  // the iteration or time limit came first (the iterate may still be usable)
  kFailure,        // the solver could not go on (numerical failure)
  kUserSuccess,
  kUserFailure,
  kNothingToDo,
};
const char* ToString(OptimizationTermination termination);  // "convergence", "no_convergence", ...

struct OptimizationSummary {
  ObjectiveKind objective_kind = ObjectiveKind::kDefault;
  Initialization initialization = Initialization::kChordal;
  SolverEngine solver = SolverEngine::kCeres;  // the engine that ran (never kAuto)
  std::size_t poses = 0;
  std::size_t edges = 0;
  std::size_t fixed_poses = 0;     // gauge: FIX vertices, or one per connected component
  double input_objective = 0.0;    // at the vertex values given
  double initial_objective = 0.0;  // after initialisation, where the solve starts
  double final_objective = 0.0;    // at the result (without robust losses)
  int iterations = 0;
  double init_seconds = 0.0;
  double solve_seconds = 0.0;
  OptimizationTermination termination = OptimizationTermination::kFailure;
  std::string message;                   // the engine's termination message (Ceres' wording)
  std::string solver_report;             // the engine's full report (timings per stage, ...)
  bool usable = false;                   // the poses written back are a usable solution
  std::size_t information_repaired = 0;  // indefinite matrices clamped to PSD

  // One line for a terminal.
  std::string BriefReport() const;
};

// Optimises the graph's vertex values in place. On failure of the solve the vertex values are left
// as the solver's best iterate and summary.usable is false; bad input (constraints to missing
// vertices, NaN values) throws InputError before anything is changed.
OptimizationSummary Optimize(PoseGraph3& graph, const OptimizerOptions& options = {});
OptimizationSummary Optimize(PoseGraph2& graph, const OptimizerOptions& options = {});
OptimizationSummary Optimize(AnyPoseGraph& graph, const OptimizerOptions& options = {});

}  // namespace cairn
