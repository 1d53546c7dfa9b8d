#include "foreground.h"

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>

namespace cairn::clusters {
namespace {

bool PlaneThrough(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                  Eigen::Vector3d* normal, double* offset) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double norm = n.norm();
  if (norm < 1e-9) return false;  // collinear
  *normal = n / norm;
  *offset = normal->dot(a);
  return true;
}

float Tolerance(const SupportPlaneOptions& o, double z) {
  return o.distance_m + o.distance_relative * static_cast<float>(z);
}

// Least-squares plane (smallest eigenvector of the scatter matrix) through `points`.
void RefinePlane(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d* normal,
                 double* offset) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d n = solver.eigenvectors().col(0);
  if (n.dot(*normal) < 0.0) n = -n;  // keep the orientation of the RANSAC plane
  *normal = n;
  *offset = n.dot(mean);
}

}  // namespace

cv::Mat ForegroundMask(const cv::Mat& depth, const cv::Mat& valid, float min_depth_m,
                       float max_depth_m) {
  cv::Mat mask(depth.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    const unsigned char* ok = valid.empty() ? nullptr : valid.ptr<unsigned char>(v);
    unsigned char* out = mask.ptr<unsigned char>(v);
    for (int u = 0; u < depth.cols; ++u)
      if (std::isfinite(z[u]) && z[u] > 0.0F && z[u] >= min_depth_m && z[u] <= max_depth_m &&
          (ok == nullptr || ok[u] != 0))
        out[u] = 255;
  }
  return mask;
}

SupportPlane FindSupportPlane(const cv::Mat& depth, const cv::Mat& foreground,
                              const PinholeCamera& camera, const SupportPlaneOptions& options) {
  SupportPlane best;
  std::vector<Eigen::Vector3d> points;
  const int step = std::max(1, options.grid_step_px);
  for (int v = step / 2; v < depth.rows; v += step)
    for (int u = step / 2; u < depth.cols; u += step)
      if (foreground.at<unsigned char>(v, u) != 0)
        points.push_back(camera.Backproject(u, v, depth.at<float>(v, u)));
  if (points.size() < 3) return best;

  // Our own index draws (std::uniform_int_distribution differs between standard libraries).
  std::mt19937_64 rng(options.seed);
  auto draw = [&]() { return static_cast<std::size_t>(rng() % points.size()); };
  auto count_inliers = [&](const Eigen::Vector3d& n, double d) {
    int inliers = 0;
    for (const Eigen::Vector3d& p : points)
      if (std::abs(n.dot(p) - d) <= Tolerance(options, p.z())) ++inliers;
    return inliers;
  };
  // Points behind the plane, seen from the camera (the origin: signed distance -d).
  const bool test_behind = options.max_behind_fraction < 1.0F;
  const double max_behind = options.max_behind_fraction * static_cast<double>(points.size());
  auto too_much_behind = [&](const Eigen::Vector3d& n, double d) {
    if (!test_behind) return false;
    const double camera_side = d > 0.0 ? -1.0 : 1.0;
    int behind = 0;
    for (const Eigen::Vector3d& p : points) {
      const double s = (n.dot(p) - d) * camera_side;
      if (s < -options.behind_factor * Tolerance(options, p.z()) && ++behind > max_behind)
        return true;
    }
    return false;
  };
  int best_inliers = 0;
  Eigen::Vector3d best_normal = Eigen::Vector3d::UnitZ();
  double best_offset = 0.0;
  for (int it = 0; it < options.iterations; ++it) {
    Eigen::Vector3d n;
    double d = 0.0;
    if (!PlaneThrough(points[draw()], points[draw()], points[draw()], &n, &d)) continue;
    const int inliers = count_inliers(n, d);
    if (inliers > best_inliers && !too_much_behind(n, d)) {
      best_inliers = inliers;
      best_normal = n;
      best_offset = d;
    }
  }
  if (best_inliers < 3) return best;
  std::vector<Eigen::Vector3d> inlier_points;
  for (const Eigen::Vector3d& p : points)
    if (std::abs(best_normal.dot(p) - best_offset) <= Tolerance(options, p.z()))
      inlier_points.push_back(p);
  RefinePlane(inlier_points, &best_normal, &best_offset);
  best.normal_camera = best_normal;
  best.offset_m = best_offset;
  best.fraction = static_cast<double>(count_inliers(best_normal, best_offset)) /
                  static_cast<double>(points.size());
  best.found = best.fraction >= options.min_fraction;
  return best;
}

int RemovePlanePixels(const cv::Mat& depth, const PinholeCamera& camera, const SupportPlane& plane,
                      const SupportPlaneOptions& options, cv::Mat& foreground) {
  if (!plane.found) return 0;
  int removed = 0;
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    unsigned char* mask = foreground.ptr<unsigned char>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (mask[u] == 0) continue;
      const Eigen::Vector3d p = camera.Backproject(u, v, z[u]);
      if (std::abs(plane.normal_camera.dot(p) - plane.offset_m) <= Tolerance(options, z[u])) {
        mask[u] = 0;
        ++removed;
      }
    }
  }
  return removed;
}

}  // namespace cairn::clusters
