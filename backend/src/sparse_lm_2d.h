#pragma once
// Levenberg-Marquardt for 2D pose graphs on their block-sparse normal equations
// (se2_normal_equations.h: AMD ordering by CHOLMOD, 3x3-block Cholesky): the batch engine for the
// default (= g2o) objective without robust losses. Internal.
//
// It takes the steps Ceres 2.1's trust-region minimiser takes with LEVENBERG_MARQUARDT,
// SPARSE_NORMAL_CHOLESKY and no Jacobi scaling, from the same residuals (RelativePose2Error):
//  - cost c(x) = 1/2 sum |r|^2; g = J^T r; H = J^T J;
//  - step dx = -(H + diag(clamp(diag H, min_lm_diagonal, max_lm_diagonal)) / radius)^-1 g, the
//    diagonal kept from the last accepted point while steps are rejected;
//  - model decrease m = -(J dx)^T (r + J dx / 2); the step is invalid unless m > 0 (and finite);
//  - step quality rho = (c(x) - c(x + dx)) / m; accepted when rho > min_relative_decrease, then
//    radius /= max(1/3, 1 - (2 rho - 1)^3) (at most max_trust_region_radius) and the decrease
//    factor is reset to 2; rejected (or invalid): radius /= factor, factor *= 2;
//  - convergence: |x - (x + dx)| <= parameter_tolerance (|x| + parameter_tolerance) (|x| taken
//    as -1 before the first accepted step, as Ceres does), or
//    |c(x) - c(x + dx)| <= function_tolerance c(x) (both before the step is taken, which it then
//    is not), or max |g| <= gradient_tolerance at an accepted point, or radius <= min radius;
//    no convergence after max_iterations; failure after max_consecutive_invalid_steps.
// The costs exclude constraints between two fixed poses (Ceres removes them as constant). One
// difference in what is reported, not in the steps: the progress report of a rejected step carries
// the gradient of the last accepted point, where Ceres reports 0.

#include <functional>
#include <string>
#include <vector>

#include "cairn/backend/optimizer.h"
#include "residual_2d.h"

namespace cairn::internal {

struct SparseLmOptions {
  int max_iterations = 500;
  double initial_trust_region_radius = 1e10;
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;
  // Ceres::Solver::Options' defaults (a test checks they agree).
  double max_trust_region_radius = 1e16;
  double min_trust_region_radius = 1e-32;
  double min_lm_diagonal = 1e-6;
  double max_lm_diagonal = 1e32;
  double min_relative_decrease = 1e-3;
  int max_consecutive_invalid_steps = 5;
  // Called after every iteration, Ceres' IterationCallback way; may be empty.
  std::function<void(const IterationReport&)> on_iteration;
};

// One constraint: the slots of its ends (poses[3 slot ..]) and its weighted residual.
struct Se2Edge {
  int slot_i = 0;
  int slot_j = 0;
  RelativePose2Error error;
};

struct SparseLmResult {
  int iterations = 0;  // as Ceres counts them: iterations recorded after iteration 0
  OptimizationTermination termination =
      OptimizationTermination::kFailure;  // convergence, no_convergence or failure
  std::string message;                    // Ceres' wording
  bool usable = false;
  std::string report;  // what ran and how long each part took
};

// Minimises sum |r|^2 over the poses `poses` ([x, y, theta] per slot, updated in place) whose
// `fixed` entry is 0. Throws InputError if CHOLMOD cannot order the pose graph.
SparseLmResult MinimizeSparseLm2d(std::vector<double>& poses, const std::vector<char>& fixed,
                                  const std::vector<Se2Edge>& edges,
                                  const SparseLmOptions& options);

}  // namespace cairn::internal
