#include "cairn/loop_closure/plane_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "cairn/graph/error.h"

namespace cairn {

namespace {

// The weighted total-least-squares plane; false when the weights vanish or the points are
// collinear (the two largest eigenvalues do not both dominate the smallest).
bool WeightedPlane(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& weights,
                   Eigen::Vector3d* normal, Eigen::Vector3d* centroid) {
  double total = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    total += weights[i];
    mean += weights[i] * points[i];
  }
  if (!(total > 0.0)) return false;
  mean /= total;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d d = points[i] - mean;
    scatter += weights[i] * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::Vector3d values = eigen.eigenvalues();  // ascending
  if (!(values(1) > 1e-12 * values(2)) || !(values(2) > 0.0)) return false;
  *normal = eigen.eigenvectors().col(0).normalized();
  *centroid = mean;
  return true;
}

}  // namespace

PlaneFit FitPlaneRobust(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<double>& sigma_m, const PlaneFitOptions& options) {
  if (sigma_m.size() != points.size()) throw InputError("plane fit: one sigma per point");
  PlaneFit fit;
  if (points.size() < 3) return fit;
  std::vector<double> weights(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!(sigma_m[i] > 0.0)) throw InputError("plane fit: sigma must be > 0");
    weights[i] = 1.0 / (sigma_m[i] * sigma_m[i]);
  }
  Eigen::Vector3d normal, centroid;
  if (!WeightedPlane(points, weights, &normal, &centroid)) return fit;
  std::vector<double> normalised(points.size());
  for (int it = 0; it < options.iterations; ++it) {
    // Residuals in units of each point's noise, scaled by their robust spread while the fit is
    // still off (1.4826 MAD, never below the noise itself).
    for (std::size_t i = 0; i < points.size(); ++i)
      normalised[i] = std::abs(normal.dot(points[i] - centroid)) / sigma_m[i];
    std::vector<double> sorted = normalised;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double scale = std::max(1.0, 1.4826 * sorted[sorted.size() / 2]);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double r = normalised[i] / (scale * options.tukey_c);
      const double w = r < 1.0 ? (1.0 - r * r) * (1.0 - r * r) : 0.0;
      weights[i] = w / (sigma_m[i] * sigma_m[i]);
    }
    if (!WeightedPlane(points, weights, &normal, &centroid)) return fit;
  }
  std::size_t inliers = 0;
  double squared = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double distance = normal.dot(points[i] - centroid);
    if (std::abs(distance) <= options.inlier_sigmas * sigma_m[i]) {
      ++inliers;
      squared += distance * distance;
    }
  }
  fit.valid = true;
  fit.normal = normal;
  fit.centroid = centroid;
  fit.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(points.size());
  fit.inlier_rms_m = inliers ? std::sqrt(squared / static_cast<double>(inliers)) : 0.0;
  return fit;
}

}  // namespace cairn
