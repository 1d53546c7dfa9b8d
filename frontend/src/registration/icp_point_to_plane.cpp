// Over 400 lines: surfaces, association and Gauss-Newton share private types.
#include "cairn/frontend/icp.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <nanoflann.hpp>
#include <opencv2/core/utility.hpp>

#include "cairn/graph/error.h"
#include "skew.h"

// Perturbation convention (the one the backend's RelativePose3Residual reads an information with):
// T_target_source = T_hat * delta, delta = Pose3(Exp(omega), dt), tangent [dt, omega], so delta is
// expressed in the source frame (a right perturbation). The backend's error for the edge
// target -> source is Z^-1 * (X_target^-1 X_source) = [dt, omega] of exactly that delta, so
// `information` (J^T J / sigma^2 with J = d residual / d [dt, omega]) is the information of that
// error, in [translation, rotation] order (checked in tests/frontend/icp_test.cpp against the
// adjoint and against the spread of Monte Carlo estimates).

namespace cairn {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// A neighbourhood whose second principal variance is below this fraction of the first is a line
// or a point: it has no plane.
constexpr double kMinNeighbourhoodAspect = 1e-3;

// nanoflann's dataset interface over a vector of points.
struct PointVectorAdaptor {
  const std::vector<Eigen::Vector3d>& points;
  size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(size_t index, size_t dim) const {
    return points[index][static_cast<Eigen::Index>(dim)];
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox& /*bbox*/) const {
    return false;  // let nanoflann compute it
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointVectorAdaptor>,
                                        PointVectorAdaptor, 3, uint32_t>;

}  // namespace

namespace internal {

// The target cloud: a kd-tree for associations and PCA normals, each computed on first use because
// ICP touches only the target points near the source, and kept for the next source. The normal
// cache is the only state written through the const interface; a per-point atomic state makes
// that safe across threads (see PointToPlaneTarget).
class PointToPlaneSurface {
 public:
  PointToPlaneSurface(std::vector<Eigen::Vector3d> points, int normal_neighbours,
                      double boundary_ratio)
      : points_(std::move(points)),
        adaptor_{points_},
        tree_(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(/*leaf_max_size=*/10)),
        normal_neighbours_(static_cast<size_t>(normal_neighbours)),
        boundary_ratio_(boundary_ratio),
        normal_state_(new std::atomic<uint8_t>[points_.size()]),
        normals_(points_.size()) {
    for (size_t i = 0; i < points_.size(); ++i) normal_state_[i].store(kUnknown);
  }

  size_t size() const { return points_.size(); }
  int normal_neighbours() const { return static_cast<int>(normal_neighbours_); }
  const Eigen::Vector3d& point(uint32_t index) const { return points_[index]; }

  // The k nearest target points (at most size()), squared distances ascending; returns how many.
  size_t Nearest(const Eigen::Vector3d& query, size_t k, uint32_t* indices,
                 double* distances_sq) const {
    return tree_.knnSearch(query.data(), k, indices, distances_sq);
  }

  // The unit normal at a target point into *normal, or false when its neighbourhood has no plane.
  bool Normal(uint32_t index, Eigen::Vector3d* normal) const {
    std::atomic<uint8_t>& state = normal_state_[index];
    uint8_t known = state.load(std::memory_order_acquire);
    if (known == kValid) {
      *normal = normals_[index];
      return true;
    }
    if (known == kNone) return false;
    if (known == kUnknown &&
        state.compare_exchange_strong(known, kComputing, std::memory_order_acq_rel)) {
      const bool valid = EstimateNormal(points_[index], &normals_[index]);
      state.store(valid ? kValid : kNone, std::memory_order_release);
      if (valid) *normal = normals_[index];
      return valid;
    }
    // Another thread is computing this normal: compute the same value without storing it.
    return EstimateNormal(points_[index], normal);
  }

 private:
  enum : uint8_t { kUnknown, kComputing, kValid, kNone };
  static constexpr size_t kStackNeighbours = 32;

  bool EstimateNormal(const Eigen::Vector3d& query, Eigen::Vector3d* normal) const {
    // The usual neighbour counts fit on the stack; larger ones fall back to the heap.
    std::array<uint32_t, kStackNeighbours> stack_indices;
    std::array<double, kStackNeighbours> stack_distances_sq;
    std::vector<uint32_t> heap_indices;
    std::vector<double> heap_distances_sq;
    uint32_t* neighbours = stack_indices.data();
    double* distances_sq = stack_distances_sq.data();
    if (normal_neighbours_ > kStackNeighbours) {
      heap_indices.resize(normal_neighbours_);
      heap_distances_sq.resize(normal_neighbours_);
      neighbours = heap_indices.data();
      distances_sq = heap_distances_sq.data();
    }
    const size_t found =
        tree_.knnSearch(query.data(), normal_neighbours_, neighbours, distances_sq);
    if (found < 3) return false;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < found; ++k) mean += points_[neighbours[k]];
    mean /= static_cast<double>(found);
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (size_t k = 0; k < found; ++k) {
      const Eigen::Vector3d d = points_[neighbours[k]] - mean;
      covariance += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(covariance);  // closed form: several times faster than the QR iteration
    const Eigen::Vector3d& variances = solver.eigenvalues();  // ascending
    if (!(variances(2) > 0.0) || variances(1) < kMinNeighbourhoodAspect * variances(2))
      return false;
    *normal = solver.eigenvectors().col(0);
    if (boundary_ratio_ > 0.0) {  // on the surface's boundary: the neighbours lie to one side
      const Eigen::Vector3d offset = mean - query;
      const Eigen::Vector3d in_plane = offset - normal->dot(offset) * *normal;
      const double radius_sq = (variances(1) + variances(2)) / static_cast<double>(found);
      if (in_plane.squaredNorm() > boundary_ratio_ * boundary_ratio_ * radius_sq) return false;
    }
    return true;
  }

  std::vector<Eigen::Vector3d> points_;
  PointVectorAdaptor adaptor_;  // refers to points_: the surface lives behind a pointer, unmoved
  KdTree tree_;
  size_t normal_neighbours_;
  double boundary_ratio_;
  std::unique_ptr<std::atomic<uint8_t>[]> normal_state_;
  mutable std::vector<Eigen::Vector3d> normals_;  // written once per point, guarded by its state
};

const PointToPlaneSurface* SurfaceOf(const PointToPlaneTarget& target) {
  return target.surface_.get();
}

}  // namespace internal

namespace {

using internal::PointToPlaneSurface;

// One point-to-plane term: the source point and the plane (point, unit normal) of its nearest
// target point.
struct Correspondence {
  Eigen::Vector3d p_source;
  Eigen::Vector3d q_target;
  Eigen::Vector3d n_target;
};

struct Associations {
  std::vector<Correspondence> pairs;
  std::vector<uint32_t> nearest;  // per source point: target index, or kNone
  static constexpr uint32_t kNone = UINT32_MAX;
};

// Per source point, what its last kd-tree query found: where the point was (in the target frame)
// and its kCandidates nearest target points. A target point not among them is at least `beyond_m`
// from there, so at least beyond_m - moved from where the point has moved to: when a candidate is
// nearer than that it is the nearest target point (triangle inequality). The pose changes of the
// later association rounds are small next to the spacing of the target points, so that most
// points need no query and the associations are the ones a query for every point would give.
constexpr size_t kCandidates = 4;
struct NearestCandidates {
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  std::array<uint32_t, kCandidates> indices{};
  size_t count = 0;        // 0: no query yet
  double nearest_m = 0.0;  // from `at` to indices[0]
  double beyond_m = 0.0;   // infinity when the whole target is listed
};

// Slack on the bounds above for the rounding of the distances.
constexpr double kBoundSlackM = 1e-9;

// Squared distance summed in nanoflann's L2_Simple order, so that it equals the one a query
// would report.
double DistanceSq(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

// The nearest target point of x, or kNone when it is farther than max_distance_m: from the
// candidates when their bounds decide it, else from the kd-tree (renewing the candidates).
uint32_t NearestWithin(const PointToPlaneSurface& target, const Eigen::Vector3d& x,
                       double max_distance_m, NearestCandidates* candidates) {
  const double max_distance_sq = max_distance_m * max_distance_m;
  if (candidates->count > 0) {
    const double moved_m = (x - candidates->at).norm();
    if (candidates->nearest_m - moved_m > max_distance_m + kBoundSlackM) return Associations::kNone;
    const double unlisted_m = candidates->beyond_m - moved_m - kBoundSlackM;
    if (unlisted_m > 0.0) {
      uint32_t nearest = candidates->indices[0];
      double nearest_sq = DistanceSq(x, target.point(nearest));
      for (size_t k = 1; k < candidates->count; ++k) {
        const double distance_sq = DistanceSq(x, target.point(candidates->indices[k]));
        if (distance_sq < nearest_sq) {
          nearest_sq = distance_sq;
          nearest = candidates->indices[k];
        }
      }
      if (nearest_sq < unlisted_m * unlisted_m)
        return nearest_sq <= max_distance_sq ? nearest : Associations::kNone;
    }
  }
  std::array<double, kCandidates> distances_sq;
  candidates->count =
      target.Nearest(x, kCandidates, candidates->indices.data(), distances_sq.data());
  candidates->at = x;
  candidates->nearest_m = std::sqrt(distances_sq[0]);
  candidates->beyond_m = candidates->count == kCandidates ? std::sqrt(distances_sq[kCandidates - 1])
                                                          : std::numeric_limits<double>::infinity();
  return distances_sq[0] <= max_distance_sq ? candidates->indices[0] : Associations::kNone;
}

constexpr size_t kAssociationChunks = 8;

// Nearest target point within d_max, with a usable normal, for every source point.
void Associate(const std::vector<Eigen::Vector3d>& source, const PointToPlaneSurface& target,
               const Pose3& T_target_source, double max_distance_m,
               std::vector<NearestCandidates>* candidates, Associations* associations) {
  associations->pairs.clear();
  associations->nearest.assign(source.size(), Associations::kNone);
  const Eigen::Matrix3d R_target_source = T_target_source.rotation_matrix();
  // The queries (most of ICP's time) run on OpenCV's threads, in fixed chunks: each point's
  // result depends on that point alone, so the associations do not depend on the thread count.
  const int chunks =
      static_cast<int>(std::min<size_t>(kAssociationChunks, source.size() / 256 + 1));
  cv::parallel_for_(cv::Range(0, chunks), [&](const cv::Range& range) {
    Eigen::Vector3d n_target;
    for (int chunk = range.start; chunk < range.end; ++chunk) {
      const size_t end =
          source.size() * static_cast<size_t>(chunk + 1) / static_cast<size_t>(chunks);
      for (size_t i = source.size() * static_cast<size_t>(chunk) / static_cast<size_t>(chunks);
           i < end; ++i) {
        const Eigen::Vector3d x = R_target_source * source[i] + T_target_source.translation;
        const uint32_t nearest = NearestWithin(target, x, max_distance_m, &(*candidates)[i]);
        if (nearest != Associations::kNone && target.Normal(nearest, &n_target))
          associations->nearest[i] = nearest;
      }
    }
  });
  Eigen::Vector3d n_target;
  for (size_t i = 0; i < source.size(); ++i) {
    const uint32_t nearest = associations->nearest[i];
    if (nearest == Associations::kNone) continue;
    target.Normal(nearest, &n_target);  // known by now: a cached read
    associations->pairs.push_back({source[i], target.point(nearest), n_target});
  }
}

// Gauss-Newton normal equations of sum_i (n_i . (T p_i - q_i))^2 at T, for the right perturbation
// T * Pose3(Exp(omega), dt): d r / d dt = m^T and d r / d omega = (p x m)^T with m = R^T n.
struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();  // J^T J
  Vector6d g = Vector6d::Zero();  // J^T r
  double sum_sq = 0.0;
  int count = 0;
  // Of the associated source points, for the unit-free tangent below.
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero();
  double sum_p_sq = 0.0;
};

// The rows are summed in the target frame, J = D [n; R p x n] with D = diag(R^T, R^T) (as
// p x R^T n = R^T (R p x n)), and rotated once at the end: H = D H' D^T, g = D g'. The upper
// triangle of H' and g' are plain arrays of unrolled scalar sums, because this loop is a large
// share of the cost of an ICP with a prepared target.
// The relative variance of a pair's residual under depth_noise_weighting (depth noise ~ z^2 in
// each view: var ~ (z_source^4 + z_target^4) / 2, 1 at 1 m), else 1.
double RelativeVariance(const Correspondence& c, bool depth_noise_weighting) {
  if (!depth_noise_weighting) return 1.0;
  const double zs = std::max(std::abs(c.p_source.z()), 0.1),
               zt = std::max(std::abs(c.q_target.z()), 0.1);
  const double zs2 = zs * zs, zt2 = zt * zt;
  return 0.5 * (zs2 * zs2 + zt2 * zt2);
}

NormalEquations Linearize(const std::vector<Correspondence>& pairs, const Pose3& T_target_source,
                          double huber_threshold_m, bool depth_noise_weighting = false) {
  const Eigen::Matrix3d R_target_source = T_target_source.rotation_matrix();
  std::array<double, 21> h{};
  std::array<double, 6> g{};
  NormalEquations equations;
  for (const Correspondence& c : pairs) {
    const Eigen::Vector3d p_rotated = R_target_source * c.p_source;
    const double residual = c.n_target.dot(p_rotated + T_target_source.translation - c.q_target);
    const Eigen::Vector3d moment = p_rotated.cross(c.n_target);
    // Huber's weight (iteratively reweighted least squares) on the residual in units of its
    // (relative) standard deviation: 1 within the threshold; times the inverse relative variance.
    const double variance = RelativeVariance(c, depth_noise_weighting);
    const double abs_residual = std::abs(residual) / std::sqrt(variance);
    const double w = (huber_threshold_m > 0.0 && abs_residual > huber_threshold_m
                          ? huber_threshold_m / abs_residual
                          : 1.0) /
                     variance;
    const double J[6] = {c.n_target.x(), c.n_target.y(), c.n_target.z(),
                         moment.x(),     moment.y(),     moment.z()};
    for (int row = 0, k = 0; row < 6; ++row) {
      const double weighted_jacobian = w * J[row];
      for (int col = row; col < 6; ++col, ++k) h[k] += weighted_jacobian * J[col];
      g[row] += weighted_jacobian * residual;
    }
    equations.sum_sq += w * residual * residual;
    equations.sum_p += c.p_source;
    equations.sum_p_sq += c.p_source.squaredNorm();
  }
  Matrix6d H_target;
  Vector6d g_target;
  for (int row = 0, k = 0; row < 6; ++row) {
    for (int col = row; col < 6; ++col, ++k) H_target(row, col) = H_target(col, row) = h[k];
    g_target(row) = g[row];
  }
  Matrix6d D = Matrix6d::Zero();
  D.topLeftCorner<3, 3>() = D.bottomRightCorner<3, 3>() = R_target_source.transpose();
  equations.H = D * H_target * D.transpose();
  equations.H = 0.5 * (equations.H + equations.H.transpose()).eval();  // exactly symmetric
  equations.g = D * g_target;
  equations.count = static_cast<int>(pairs.size());
  return equations;
}

// The normal equations in a unit-free tangent [u, phi]: u the translation of the centroid c of the
// associated source points, phi the rotation about c times their RMS radius L, so that every
// direction is a point displacement in metres and the eigenvalues compare across directions
// whatever the distance of the source origin; divided by the count, a direction every residual
// sees fully has eigenvalue ~1. [dt; omega] = A [u; phi] with dt = u + c x omega, omega = phi / L.
struct UnitFreeEquations {
  Matrix6d A = Matrix6d::Identity();
  Eigen::SelfAdjointEigenSolver<Matrix6d> solver;  // of A^T H A / count
};

UnitFreeEquations ToUnitFree(const NormalEquations& equations) {
  const double count = static_cast<double>(equations.count);
  const Eigen::Vector3d centroid = equations.sum_p / count;
  const double radius_sq = equations.sum_p_sq / count - centroid.squaredNorm();
  const double radius = radius_sq > 0.0 ? std::sqrt(radius_sq) : 1.0;
  UnitFreeEquations unit_free;
  unit_free.A.topRightCorner<3, 3>() = internal::Skew(centroid) / radius;
  unit_free.A.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() / radius;
  unit_free.solver.compute(unit_free.A.transpose() * equations.H * unit_free.A / count);
  return unit_free;
}

// The Gauss-Newton step restricted to the directions the data constrains: along an unconstrained
// direction (a plane's in-plane motion) the step is zero instead of a term driven by normal noise.
Vector6d SolveConstrainedStep(const NormalEquations& equations, double degeneracy_ratio) {
  const UnitFreeEquations unit_free = ToUnitFree(equations);
  const Vector6d g = unit_free.A.transpose() * equations.g / static_cast<double>(equations.count);
  const Vector6d& eigenvalues = unit_free.solver.eigenvalues();
  const double constrained_above = degeneracy_ratio * eigenvalues(5);
  Vector6d step = Vector6d::Zero();
  for (int i = 0; i < 6; ++i) {
    if (!(eigenvalues(i) > constrained_above)) continue;
    const auto v = unit_free.solver.eigenvectors().col(i);
    step -= v * (v.dot(g) / eigenvalues(i));
  }
  return unit_free.A * step;
}

bool IsBelowTolerances(const Pose3& change, const IcpOptions& options) {
  return change.translation.norm() < options.translation_tolerance_m &&
         change.angle() < options.rotation_tolerance_rad;
}

// Gauss-Newton to convergence on fixed correspondences. With the associations fixed the solution
// depends on them alone, so that associations seen before mean the outer loop has settled.
Pose3 SolveForCorrespondences(const std::vector<Correspondence>& pairs, Pose3 T_target_source,
                              const IcpOptions& options, double huber_threshold_m) {
  constexpr int kMaxSteps = 10;
  for (int step_count = 0; step_count < kMaxSteps; ++step_count) {
    const NormalEquations equations =
        Linearize(pairs, T_target_source, huber_threshold_m, options.depth_noise_weighting);
    const Vector6d step = SolveConstrainedStep(equations, options.degeneracy_ratio);
    const Pose3 increment = Pose3::FromRotationVector(step.tail<3>(), step.head<3>());
    T_target_source = T_target_source * increment;
    T_target_source.rotation.normalize();
    // Well inside the outer tolerance: the outer loop compares whole solutions.
    if (step.head<3>().norm() < 1e-3 * options.translation_tolerance_m &&
        step.tail<3>().norm() < 1e-3 * options.rotation_tolerance_rad)
      break;
  }
  return T_target_source;
}

void CheckOptions(const IcpOptions& options) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("IcpOptions: " + what);
  };
  require(options.max_correspondence_distance_m > 0.0,
          "max_correspondence_distance_m must be positive");
  require(options.max_iterations >= 1, "max_iterations must be at least 1");
  require(options.translation_tolerance_m >= 0.0 && options.rotation_tolerance_rad >= 0.0,
          "tolerances must not be negative");
  require(options.normal_neighbours >= 3, "normal_neighbours must be at least 3");
  require(options.boundary_ratio >= 0.0, "boundary_ratio must not be negative");
  require(options.huber_k >= 0.0, "huber_k must not be negative");
  require(options.min_correspondences >= 6, "min_correspondences must be at least 6");
  require(options.degeneracy_ratio >= 0.0 && options.degeneracy_ratio < 1.0,
          "degeneracy_ratio must be in [0, 1)");
  require(options.min_sigma_m > 0.0, "min_sigma_m must be positive");
  require(options.max_source_points >= 0, "max_source_points must not be negative");
}

void CheckNormalNeighbours(int normal_neighbours) {
  if (normal_neighbours < 3)
    throw InputError("PointToPlaneTarget: normal_neighbours must be at least 3");
}

// The finite points, or with max_points > 0 at most max_points of them evenly spread over the input
// order (the k-th of m from floor(k n / m)).
std::vector<Eigen::Vector3d> FinitePoints(const std::vector<Eigen::Vector3d>& points,
                                          size_t max_points = 0) {
  std::vector<Eigen::Vector3d> finite;
  finite.reserve(points.size());
  for (const Eigen::Vector3d& p : points)
    if (p.allFinite()) finite.push_back(p);
  if (max_points == 0 || finite.size() <= max_points) return finite;
  std::vector<Eigen::Vector3d> subset(max_points);
  for (size_t k = 0; k < max_points; ++k) subset[k] = finite[k * finite.size() / max_points];
  return subset;
}

// Huber's threshold for an association round: huber_k robust standard deviations (1.4826 times
// the median absolute point-to-plane residual at the round's start), at least huber_k times a
// quarter of min_sigma_m; 0 (plain least squares) when huber_k is 0.
double HuberThreshold(const std::vector<Correspondence>& pairs, const Pose3& T_target_source,
                      const IcpOptions& options) {
  if (!(options.huber_k > 0.0) || pairs.empty()) return 0.0;
  const Eigen::Matrix3d R = T_target_source.rotation_matrix();
  std::vector<double> residuals(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i)
    residuals[i] = std::abs(pairs[i].n_target.dot(
                       R * pairs[i].p_source + T_target_source.translation - pairs[i].q_target)) /
                   std::sqrt(RelativeVariance(pairs[i], options.depth_noise_weighting));
  auto middle = residuals.begin() + static_cast<std::ptrdiff_t>(residuals.size() / 2);
  std::nth_element(residuals.begin(), middle, residuals.end());
  return options.huber_k * std::max(1.4826 * *middle, 0.25 * options.min_sigma_m);
}

std::string TooFewCorrespondences(int count, const IcpOptions& options) {
  return "only " + std::to_string(count) + " correspondences within " +
         std::to_string(options.max_correspondence_distance_m) + " m (need " +
         std::to_string(options.min_correspondences) + ")";
}

// Statistics, information and degeneracy at the solution.
void DescribeSolution(const NormalEquations& equations, const IcpOptions& options,
                      IcpResult* result) {
  result->correspondences = equations.count;
  result->rmse_m = std::sqrt(equations.sum_sq / equations.count);
  const double sigma_m = std::max(result->rmse_m, options.min_sigma_m);
  result->hessian_eigenvalues =
      Eigen::SelfAdjointEigenSolver<Matrix6d>(equations.H, Eigen::EigenvaluesOnly).eigenvalues();
  const UnitFreeEquations unit_free = ToUnitFree(equations);
  result->normalized_eigenvalues = unit_free.solver.eigenvalues();
  result->weakest_direction = unit_free.solver.eigenvectors().col(0);
  const double constrained_above = options.degeneracy_ratio * result->normalized_eigenvalues(5);
  result->degenerate = !(result->normalized_eigenvalues(0) >= constrained_above);
  if (!result->degenerate) {
    result->information = equations.H / (sigma_m * sigma_m);
    return;
  }
  // The step left the unconstrained directions at the guess: they get no information, rather than
  // the little that the normals' noise puts into J^T J there.
  Matrix6d constrained = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    if (!(result->normalized_eigenvalues(i) > constrained_above)) continue;
    const auto v = unit_free.solver.eigenvectors().col(i);
    constrained += result->normalized_eigenvalues(i) * v * v.transpose();
  }
  const Matrix6d A_inverse = unit_free.A.inverse();
  const Matrix6d H_constrained =
      A_inverse.transpose() * constrained * A_inverse * static_cast<double>(equations.count);
  result->information = 0.5 * (H_constrained + H_constrained.transpose()) / (sigma_m * sigma_m);
}

}  // namespace

PointToPlaneTarget::PointToPlaneTarget(std::vector<Eigen::Vector3d> points, int normal_neighbours,
                                       double boundary_ratio) {
  CheckNormalNeighbours(normal_neighbours);
  if (!(boundary_ratio >= 0.0))
    throw InputError("PointToPlaneTarget: boundary_ratio must not be negative");
  points.erase(std::remove_if(points.begin(), points.end(),
                              [](const Eigen::Vector3d& p) { return !p.allFinite(); }),
               points.end());
  surface_ = std::make_unique<const PointToPlaneSurface>(std::move(points), normal_neighbours,
                                                         boundary_ratio);
}

PointToPlaneTarget::PointToPlaneTarget(PointToPlaneTarget&&) noexcept = default;
PointToPlaneTarget& PointToPlaneTarget::operator=(PointToPlaneTarget&&) noexcept = default;
PointToPlaneTarget::~PointToPlaneTarget() = default;

size_t PointToPlaneTarget::size() const { return surface_ ? surface_->size() : 0; }

int PointToPlaneTarget::normal_neighbours() const {
  return surface_ ? surface_->normal_neighbours() : 0;
}

std::string DescribeDirection(const Eigen::Matrix<double, 6, 1>& unit_free_direction) {
  const Eigen::Vector3d translation = unit_free_direction.head<3>();
  const Eigen::Vector3d rotation = unit_free_direction.tail<3>();
  const bool is_translation = translation.norm() >= rotation.norm();
  Eigen::Vector3d axis = is_translation ? translation : rotation;
  if (axis.norm() > 0.0) axis.normalize();
  // The sign of an eigenvector is arbitrary: show the axis with its largest component positive.
  Eigen::Index largest = 0;
  axis.cwiseAbs().maxCoeff(&largest);
  if (axis(largest) < 0.0) axis = -axis;
  // Rounded to the two decimals shown, and +0.0 so that no component prints as "-0.00".
  for (int i = 0; i < 3; ++i) axis(i) = std::round(axis(i) * 100.0) / 100.0 + 0.0;
  char text[96];
  std::snprintf(text, sizeof(text), "%s (%.2f, %.2f, %.2f)",
                is_translation ? "translation along" : "rotation about", axis.x(), axis.y(),
                axis.z());
  return text;
}

const char* ToString(IcpTermination termination) {
  switch (termination) {
    case IcpTermination::kConverged:
      return "converged";
    case IcpTermination::kNoFinitePoints:
      return "no_finite_points";
    case IcpTermination::kTooFewCorrespondences:
      return "too_few_correspondences";
    case IcpTermination::kMaxIterations:
      return "max_iterations";
  }
  return "no_finite_points";
}

IcpResult AlignPointToPlane(const std::vector<Eigen::Vector3d>& source,
                            const PointToPlaneTarget& target, const Pose3& T_target_source_guess,
                            const IcpOptions& options) {
  CheckOptions(options);
  IcpResult result;
  result.T_target_source = T_target_source_guess;
  const std::vector<Eigen::Vector3d> source_points =
      FinitePoints(source, static_cast<size_t>(options.max_source_points));
  if (source_points.empty() || target.empty()) {
    result.termination = IcpTermination::kNoFinitePoints;
    result.message = source_points.empty() ? "source cloud has no finite points"
                                           : "target cloud has no finite points";
    return result;
  }
  const PointToPlaneSurface& surface = *internal::SurfaceOf(target);
  const double d_max = options.max_correspondence_distance_m;

  // Alternate nearest-neighbour association and the exact solution for it until the pose stops
  // moving or the associations repeat (a few points flipping between two target points make the
  // pose cycle with steps above the tolerances).
  Pose3& T_target_source = result.T_target_source;
  std::vector<std::vector<uint32_t>> seen_associations;
  std::vector<NearestCandidates> candidates(source_points.size());
  Associations associations;
  associations.pairs.reserve(source_points.size());
  bool settled = false;
  double huber_threshold_m = 0.0;
  while (true) {
    Associate(source_points, surface, T_target_source, d_max, &candidates, &associations);
    if (static_cast<int>(associations.pairs.size()) < options.min_correspondences) {
      result.termination = IcpTermination::kTooFewCorrespondences;
      result.message = TooFewCorrespondences(static_cast<int>(associations.pairs.size()), options);
      return result;
    }
    for (const auto& earlier : seen_associations)
      settled = settled || earlier == associations.nearest;
    if (settled || result.iterations == options.max_iterations) break;
    const Pose3 T_previous = T_target_source;
    huber_threshold_m = HuberThreshold(associations.pairs, T_target_source, options);
    T_target_source =
        SolveForCorrespondences(associations.pairs, T_target_source, options, huber_threshold_m);
    ++result.iterations;
    // Once settled, one more association at the final pose gives the information.
    settled = IsBelowTolerances(T_previous.inverse() * T_target_source, options);
    seen_associations.push_back(associations.nearest);
  }
  const NormalEquations at_solution = Linearize(associations.pairs, T_target_source,
                                                huber_threshold_m, options.depth_noise_weighting);
  DescribeSolution(at_solution, options, &result);
  result.termination = settled ? IcpTermination::kConverged : IcpTermination::kMaxIterations;
  if (!settled)
    result.message = "no convergence in " + std::to_string(options.max_iterations) + " iterations";
  return result;
}

IcpResult AlignPointToPlane(const std::vector<Eigen::Vector3d>& source,
                            const std::vector<Eigen::Vector3d>& target,
                            const Pose3& T_target_source_guess, const IcpOptions& options) {
  CheckOptions(options);
  return AlignPointToPlane(
      source, PointToPlaneTarget(target, options.normal_neighbours, options.boundary_ratio),
      T_target_source_guess, options);
}

}  // namespace cairn
