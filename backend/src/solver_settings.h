#pragma once
// Ceres solver settings shared by the batch and incremental optimisers. Internal.

#include <ceres/solver.h>

#include "cairn/backend/optimizer.h"

namespace cairn::internal {

inline ceres::Solver::Options MakeSolverOptions(const OptimizerOptions& options) {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  // No column scaling: the Cholesky factorisation does not need it, and Levenberg-Marquardt's
  // damping diag(J^T J) is the same in scaled and unscaled variables up to its clamping to
  // [min_lm_diagonal, max_lm_diagonal] (scaling costs 2-3 % of a solve).
  o.jacobi_scaling = false;
  o.max_num_iterations = options.max_iterations;
  o.initial_trust_region_radius = options.initial_trust_region_radius;
  o.num_threads = options.num_threads;
  o.function_tolerance =
      options.function_tolerance.value_or(DefaultFunctionTolerance(options.objective));
  o.gradient_tolerance = options.gradient_tolerance;
  o.parameter_tolerance = options.parameter_tolerance;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

inline OptimizationTermination TerminationOf(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
      return OptimizationTermination::kConvergence;
    case ceres::NO_CONVERGENCE:
      return OptimizationTermination::kNoConvergence;
    case ceres::FAILURE:
      return OptimizationTermination::kFailure;
    case ceres::USER_SUCCESS:
      return OptimizationTermination::kUserSuccess;
    case ceres::USER_FAILURE:
      return OptimizationTermination::kUserFailure;
  }
  return OptimizationTermination::kFailure;
}

}  // namespace cairn::internal
