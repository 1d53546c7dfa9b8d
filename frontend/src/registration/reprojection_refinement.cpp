#include "cairn/frontend/reprojection_refinement.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "cairn/graph/error.h"
#include "skew.h"

namespace cairn {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix36d = Eigen::Matrix<double, 3, 6>;

// Points closer to a camera's plane than this (metres) are not projected.
constexpr double kMinDepthM = 1e-3;

void CheckInput(const ReprojectionPairs& pairs, const Matrix6d& prior_information,
                const ReprojectionRefinementOptions& options) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("RefineByReprojection: " + what);
  };
  const std::size_t n = pairs.points_a.size();
  require(pairs.points_b.size() == n, std::to_string(n) + " points in view a but " +
                                          std::to_string(pairs.points_b.size()) + " in view b");
  require(pairs.keypoint_scale.empty() || pairs.keypoint_scale.size() == n,
          std::to_string(pairs.keypoint_scale.size()) + " keypoint scales for " +
              std::to_string(n) + " pairs");
  for (double s : pairs.keypoint_scale)
    require(std::isfinite(s) && s > 0.0, "keypoint scales must be positive");
  require(std::isfinite(pairs.focal_x) && pairs.focal_x > 0.0 && std::isfinite(pairs.focal_y) &&
              pairs.focal_y > 0.0,
          "focal lengths must be positive");
  require(prior_information.allFinite(), "the prior information is not finite");
  require(options.pixel_sigma > 0.0, "pixel_sigma must be positive");
  require(options.huber_k > 0.0, "huber_k must be positive");
  require(options.max_iterations >= 1, "max_iterations must be at least 1");
  require(options.translation_tolerance_m >= 0.0 && options.rotation_tolerance_rad >= 0.0,
          "tolerances must not be negative");
  require(options.min_pairs >= 3, "min_pairs must be at least 3");
}

struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();  // J^T W J
  Vector6d g = Vector6d::Zero();  // J^T W r
  double sum_sq_px = 0.0;         // unweighted squared residuals, px^2
  int pairs = 0;                  // pairs with both points in front of both cameras

  void Add(const NormalEquations& o) {
    H += o.H;
    g += o.g;
    sum_sq_px += o.sum_sq_px;
    pairs += o.pairs;
  }
};

// Adds the residual F (pi(x) - observed), px, with d x / d delta = J_x, Huber-weighted in units of
// sigma_px. False when x is behind the camera.
bool AddReprojection(const Eigen::Vector3d& x, const Matrix36d& J_x,
                     const Eigen::Vector3d& observed_point, const ReprojectionPairs& pairs,
                     double sigma_px, double huber_k, NormalEquations* equations) {
  if (!(x.z() > kMinDepthM)) return false;
  const double inv_z = 1.0 / x.z();
  const double fx = pairs.focal_x, fy = pairs.focal_y;
  const Eigen::Vector2d r(fx * (x.x() * inv_z - observed_point.x() / observed_point.z()),
                          fy * (x.y() * inv_z - observed_point.y() / observed_point.z()));
  Eigen::Matrix<double, 2, 3> J_pi;
  J_pi << fx * inv_z, 0.0, -fx * x.x() * inv_z * inv_z, 0.0, fy * inv_z,
      -fy * x.y() * inv_z * inv_z;
  const Eigen::Matrix<double, 2, 6> J = J_pi * J_x;
  const double normalised = r.norm() / sigma_px;
  const double w = (normalised > huber_k ? huber_k / normalised : 1.0) / (sigma_px * sigma_px);
  equations->H.noalias() += w * J.transpose() * J;
  equations->g.noalias() += w * J.transpose() * r;
  equations->sum_sq_px += r.squaredNorm();
  return true;
}

// Both reprojections of every pair at T_a_b, for the right perturbation T_a_b * (Exp(omega), dt):
// view b's point into a, x_a = R (Exp(omega) p_b + dt) + t, d x_a = R [I, -[p_b]x];
// view a's point into b, x_b = Exp(-omega) (R^T (p_a - t) - dt), d x_b = [-I, [x_b]x].
NormalEquations Linearize(const ReprojectionPairs& pairs, const Pose3& T_a_b,
                          const ReprojectionRefinementOptions& options) {
  const Eigen::Matrix3d R = T_a_b.rotation_matrix();
  const Pose3 T_b_a = T_a_b.inverse();
  NormalEquations equations;
  for (std::size_t i = 0; i < pairs.points_a.size(); ++i) {
    const Eigen::Vector3d& p_a = pairs.points_a[i];
    const Eigen::Vector3d& p_b = pairs.points_b[i];
    if (!(p_a.z() > kMinDepthM) || !(p_b.z() > kMinDepthM)) continue;
    const double sigma_px =
        options.pixel_sigma * (pairs.keypoint_scale.empty() ? 1.0 : pairs.keypoint_scale[i]);
    const Eigen::Vector3d x_a = T_a_b * p_b;
    Matrix36d J_a;
    J_a << R, -R * internal::Skew(p_b);
    const Eigen::Vector3d x_b = T_b_a * p_a;
    Matrix36d J_b;
    J_b << -Eigen::Matrix3d::Identity(), internal::Skew(x_b);
    NormalEquations pair;
    if (!AddReprojection(x_a, J_a, p_a, pairs, sigma_px, options.huber_k, &pair) ||
        !AddReprojection(x_b, J_b, p_b, pairs, sigma_px, options.huber_k, &pair))
      continue;
    pair.pairs = 1;
    equations.Add(pair);
  }
  return equations;
}

// The prior's residual: the pose's offset from the guess, [translation, rotation vector].
Vector6d OffsetFrom(const Pose3& T_guess, const Pose3& T) {
  const Pose3 offset = T_guess.inverse() * T;
  const Eigen::AngleAxisd rotation(offset.rotation);
  Vector6d tangent;
  tangent << offset.translation, rotation.axis() * rotation.angle();
  return tangent;
}

std::string TooFewPairs(int pairs, const ReprojectionRefinementOptions& options) {
  return std::to_string(pairs) + " pairs in front of both cameras, need " +
         std::to_string(options.min_pairs);
}

}  // namespace

ReprojectionRefinementResult RefineByReprojection(
    const ReprojectionPairs& pairs, const Pose3& T_a_b_guess,
    const Eigen::Matrix<double, 6, 6>& prior_information,
    const ReprojectionRefinementOptions& options) {
  CheckInput(pairs, prior_information, options);
  ReprojectionRefinementResult result;
  result.T_a_b = T_a_b_guess;
  Pose3 T_a_b = T_a_b_guess;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    NormalEquations equations = Linearize(pairs, T_a_b, options);
    if (equations.pairs < options.min_pairs) {
      result.message = TooFewPairs(equations.pairs, options);
      return result;
    }
    equations.H += prior_information;
    equations.g += prior_information * OffsetFrom(T_a_b_guess, T_a_b);
    const Eigen::LDLT<Matrix6d> solver(equations.H);
    const Vector6d step = -solver.solve(equations.g);
    if (solver.info() != Eigen::Success || !solver.isPositive() || !step.allFinite()) {
      result.message = "the pairs and the prior do not constrain every direction of the pose";
      return result;
    }
    T_a_b = T_a_b * Pose3::FromRotationVector(step.tail<3>(), step.head<3>());
    T_a_b.rotation.normalize();
    result.iterations = iteration + 1;
    if (step.head<3>().norm() < options.translation_tolerance_m &&
        step.tail<3>().norm() < options.rotation_tolerance_rad)
      break;
  }
  const NormalEquations equations = Linearize(pairs, T_a_b, options);
  if (equations.pairs < options.min_pairs) {
    result.message = TooFewPairs(equations.pairs, options);
    return result;
  }
  result.converged = true;
  result.T_a_b = T_a_b;
  result.information = equations.H + prior_information;
  result.information = 0.5 * (result.information + result.information.transpose()).eval();
  result.pairs = equations.pairs;
  result.rms_px = std::sqrt(equations.sum_sq_px / (4.0 * equations.pairs));
  return result;
}

}  // namespace cairn
