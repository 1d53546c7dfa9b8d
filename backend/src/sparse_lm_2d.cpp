#include "sparse_lm_2d.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>

#include "se2_normal_equations.h"

namespace cairn::internal {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string Format(const char* format, double a, double b) {
  char text[160];
  std::snprintf(text, sizeof(text), format, a, b);
  return text;
}

// The problem as the minimiser sees it: free poses, per-constraint residuals and Jacobians at the
// current point, and the normal equations assembled from them.
class Problem {
 public:
  Problem(std::vector<double>& poses, const std::vector<char>& fixed,
          const std::vector<Se2Edge>& edges)
      : poses_(poses), edges_(edges), free_(fixed.size(), -1) {
    for (std::size_t s = 0; s < fixed.size(); ++s)
      if (!fixed[s]) free_[s] = num_free_++;
    std::vector<int> ends_i(edges.size()), ends_j(edges.size());
    for (std::size_t k = 0; k < edges.size(); ++k) {
      ends_i[k] = free_[edges[k].slot_i];
      ends_j[k] = free_[edges[k].slot_j];
      if (ends_i[k] < 0 && ends_j[k] < 0) {
        double r[3];
        edges[k].error.Evaluate(&poses[3 * edges[k].slot_i], &poses[3 * edges[k].slot_j], r,
                                nullptr, nullptr);
        fixed_cost_ += 0.5 * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
      } else {
        active_.push_back(k);
      }
    }
    normal_ = std::make_unique<Se2NormalEquations>(num_free_, ends_i, ends_j);
    residuals_.resize(3 * edges.size());
    jacobians_.resize(18 * edges.size());
    candidate_ = poses;
  }

  int NumParameters() const { return 3 * num_free_; }
  double FixedCost() const { return fixed_cost_; }
  Se2NormalEquations& Normal() { return *normal_; }

  // Cost at the current poses with residuals, Jacobians, H and g; returns the cost.
  double EvaluateAndAssemble() {
    normal_->SetZero();
    double cost = 0.0;
    for (std::size_t k : active_) {
      const Se2Edge& e = edges_[k];
      double* r = &residuals_[3 * k];
      double* J = &jacobians_[18 * k];
      e.error.Evaluate(&poses_[3 * e.slot_i], &poses_[3 * e.slot_j], r, J, J + 9);
      cost += r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
      normal_->Add(k, r, J, J + 9);
    }
    return 0.5 * cost;
  }

  // Model decrease -(J dx)^T (r + J dx / 2) of the step dx (3 per free pose).
  double ModelCostChange(const std::vector<double>& dx) const {
    double change = 0.0;
    for (std::size_t k : active_) {
      const Se2Edge& e = edges_[k];
      const double* r = &residuals_[3 * k];
      const double* J = &jacobians_[18 * k];
      double m[3] = {0.0, 0.0, 0.0};
      const int ends[2] = {free_[e.slot_i], free_[e.slot_j]};
      for (int end = 0; end < 2; ++end) {
        if (ends[end] < 0) continue;
        const double* A = J + 9 * end;
        const double* d = &dx[3 * ends[end]];
        for (int row = 0; row < 3; ++row)
          m[row] += A[3 * row] * d[0] + A[3 * row + 1] * d[1] + A[3 * row + 2] * d[2];
      }
      for (int row = 0; row < 3; ++row) change -= m[row] * (r[row] + 0.5 * m[row]);
    }
    return change;
  }

  // candidate = poses + dx; returns |poses - candidate| over the free parameters.
  double SetCandidate(const std::vector<double>& dx) {
    double squared = 0.0;
    for (std::size_t s = 0; s < free_.size(); ++s) {
      const int v = free_[s];
      if (v < 0) continue;
      for (int c = 0; c < 3; ++c) {
        candidate_[3 * s + c] = poses_[3 * s + c] + dx[3 * v + c];
        const double d = poses_[3 * s + c] - candidate_[3 * s + c];
        squared += d * d;
      }
    }
    return std::sqrt(squared);
  }
  // Cost at the candidate; the largest double if it is not finite (Ceres' failed evaluation).
  double CandidateCost() const {
    double cost = 0.0;
    for (std::size_t k : active_) {
      const Se2Edge& e = edges_[k];
      double r[3];
      e.error.Evaluate(&candidate_[3 * e.slot_i], &candidate_[3 * e.slot_j], r, nullptr, nullptr);
      cost += r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    }
    return std::isfinite(cost) ? 0.5 * cost : std::numeric_limits<double>::max();
  }
  void AcceptCandidate() {
    for (std::size_t s = 0; s < free_.size(); ++s)
      if (free_[s] >= 0)
        for (int c = 0; c < 3; ++c) poses_[3 * s + c] = candidate_[3 * s + c];
  }
  double ParameterNorm() const {
    double squared = 0.0;
    for (std::size_t s = 0; s < free_.size(); ++s)
      if (free_[s] >= 0)
        for (int c = 0; c < 3; ++c) squared += poses_[3 * s + c] * poses_[3 * s + c];
    return std::sqrt(squared);
  }

 private:
  std::vector<double>& poses_;
  const std::vector<Se2Edge>& edges_;
  std::vector<int> free_;  // per slot: free-pose index, -1 if fixed
  int num_free_ = 0;
  std::vector<std::size_t> active_;  // constraints with a free end
  double fixed_cost_ = 0.0;
  std::unique_ptr<Se2NormalEquations> normal_;
  std::vector<double> residuals_, jacobians_, candidate_;
};

double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

SparseLmResult MinimizeSparseLm2d(std::vector<double>& poses, const std::vector<char>& fixed,
                                  const std::vector<Se2Edge>& edges,
                                  const SparseLmOptions& options) {
  const auto start = Clock::now();
  SparseLmResult result;
  Problem problem(poses, fixed, edges);
  const double setup_seconds = SecondsSince(start);
  const int n = problem.NumParameters();
  double evaluate_seconds = 0.0, linear_seconds = 0.0;
  int linear_solves = 0;
  auto report = [&] {
    std::string text = "sparse-lm (3x3-block Cholesky, AMD ordering of the pose graph, " +
                       std::to_string(problem.Normal().FactorBlocks()) +
                       " blocks in L): " + std::to_string(n) + " parameters, " +
                       std::to_string(edges.size()) + " residual blocks, " +
                       std::to_string(result.iterations) + " iterations, " +
                       std::to_string(linear_solves) + " linear solves\n";
    text += Format(
        "  set-up (pattern, ordering, analysis)  %.6f s\n  residuals and normal "
        "equations       %.6f s\n",
        setup_seconds, evaluate_seconds);
    text += Format(
        "  factorisation and solve               %.6f s\n  total                       "
        "          %.6f s\n",
        linear_seconds, SecondsSince(start));
    text +=
        std::string("Termination: ") + ToString(result.termination) + " (" + result.message + ")\n";
    return text;
  };
  auto finish = [&](OptimizationTermination termination, const std::string& message) {
    result.termination = termination;
    result.message = message;
    result.usable = result.termination != OptimizationTermination::kFailure;
    result.report = report();
    return result;
  };
  if (n == 0) return finish(OptimizationTermination::kConvergence, "no free poses to optimise");

  auto timed = [](double& seconds, auto&& f) {
    const auto t = Clock::now();
    auto value = f();
    seconds += SecondsSince(t);
    return value;
  };
  double x_cost = timed(evaluate_seconds, [&] { return problem.EvaluateAndAssemble(); });
  // Ceres 2.1 leaves |x| at -1 (its "invalid value") until the first step is accepted, so the
  // parameter tolerance cannot stop the first iteration; copied, to take the same steps.
  double x_norm = -1.0;
  double gradient_max_norm = MaxAbs(problem.Normal().Gradient());
  double radius = options.initial_trust_region_radius;
  double decrease_factor = 2.0;
  bool reuse_diagonal = false;
  int consecutive_invalid = 0;
  std::vector<double> diagonal(n), damping(n), step(n);

  // Iteration `iteration` is over: report it, then Ceres' checks after an iteration. Returns the
  // termination word, or null to go on.
  IterationReport iteration_report;
  std::string message;
  auto finalize = [&](int iteration, bool successful, double cost,
                      double step_norm) -> std::optional<OptimizationTermination> {
    iteration_report.iteration = iteration;
    iteration_report.objective = 2.0 * (cost + problem.FixedCost());
    iteration_report.gradient_max_norm = gradient_max_norm;
    iteration_report.step_norm = step_norm;
    iteration_report.seconds = SecondsSince(start);
    result.iterations = iteration;
    if (options.on_iteration) options.on_iteration(iteration_report);
    if (iteration >= options.max_iterations) {
      message = "Maximum number of iterations reached. Number of iterations: " +
                std::to_string(iteration) + ".";
      return OptimizationTermination::kNoConvergence;
    }
    if (successful && gradient_max_norm <= options.gradient_tolerance) {
      message = Format("Gradient tolerance reached. Gradient max norm: %e <= %e", gradient_max_norm,
                       options.gradient_tolerance);
      return OptimizationTermination::kConvergence;
    }
    if (!(radius > options.min_trust_region_radius)) {
      message = Format("Minimum trust region radius reached. Trust region radius: %e <= %e", radius,
                       options.min_trust_region_radius);
      return OptimizationTermination::kConvergence;
    }
    return std::nullopt;
  };

  if (const std::optional<OptimizationTermination> word = finalize(0, true, x_cost, 0.0))
    return finish(*word, message);
  for (int iteration = 1;; ++iteration) {
    // The Levenberg-Marquardt step.
    if (!reuse_diagonal) {
      problem.Normal().Diagonal(diagonal);
      for (double& d : diagonal)
        d = std::min(std::max(d, options.min_lm_diagonal), options.max_lm_diagonal);
    }
    for (int q = 0; q < n; ++q) damping[q] = diagonal[q] / radius;
    std::string why;
    const bool solved =
        timed(linear_seconds, [&] { return problem.Normal().SolveDamped(damping, step, &why); });
    ++linear_solves;
    bool valid =
        solved && std::all_of(step.begin(), step.end(), [](double v) { return std::isfinite(v); });
    double model_cost_change = 0.0;
    if (valid) {
      for (double& v : step) v = -v;
      model_cost_change = problem.ModelCostChange(step);
      valid = model_cost_change > 0.0;
    }
    if (!valid) {
      if (++consecutive_invalid >= options.max_consecutive_invalid_steps)
        return finish(OptimizationTermination::kFailure,
                      "Number of consecutive invalid steps more than "
                      "Solver::Options::max_num_consecutive_invalid_steps: " +
                          std::to_string(options.max_consecutive_invalid_steps) +
                          (why.empty() ? std::string() : " (last: " + why + ")"));
      radius /= decrease_factor;
      decrease_factor *= 2.0;
      reuse_diagonal = true;
      if (const std::optional<OptimizationTermination> word =
              finalize(iteration, false, x_cost, 0.0))
        return finish(*word, message);
      continue;
    }
    consecutive_invalid = 0;

    // The candidate point.
    const double step_norm = problem.SetCandidate(step);
    const double candidate_cost = timed(evaluate_seconds, [&] { return problem.CandidateCost(); });
    const double step_size_tolerance =
        options.parameter_tolerance * (x_norm + options.parameter_tolerance);
    if (step_norm <= step_size_tolerance)
      return finish(
          OptimizationTermination::kConvergence,
          Format("Parameter tolerance reached. Relative step_norm: %e <= %e.",
                 step_norm / (x_norm + options.parameter_tolerance), options.parameter_tolerance));
    const double cost_change = x_cost - candidate_cost;
    if (std::abs(cost_change) <= options.function_tolerance * x_cost)
      return finish(OptimizationTermination::kConvergence,
                    Format("Function tolerance reached. |cost_change|/cost: %e <= %e",
                           std::abs(cost_change) / x_cost, options.function_tolerance));

    const double relative_decrease = candidate_cost >= std::numeric_limits<double>::max()
                                         ? std::numeric_limits<double>::lowest()
                                         : cost_change / model_cost_change;
    const bool successful = relative_decrease > options.min_relative_decrease;
    double reported_cost = candidate_cost;
    if (successful) {
      problem.AcceptCandidate();
      x_norm = problem.ParameterNorm();
      x_cost = timed(evaluate_seconds, [&] { return problem.EvaluateAndAssemble(); });
      reported_cost = x_cost;
      gradient_max_norm = MaxAbs(problem.Normal().Gradient());
      radius =
          std::min(options.max_trust_region_radius,
                   radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * relative_decrease - 1.0, 3)));
      decrease_factor = 2.0;
      reuse_diagonal = false;
    } else {
      radius /= decrease_factor;
      decrease_factor *= 2.0;
      reuse_diagonal = true;
    }
    if (const std::optional<OptimizationTermination> word =
            finalize(iteration, successful, reported_cost, step_norm))
      return finish(*word, message);
  }
}

}  // namespace cairn::internal
