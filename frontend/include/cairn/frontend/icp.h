#pragma once
// Point-to-plane ICP with a maximum association distance d_max (seed 000 Eq. 8, seed 002
// Sect. 4.1), nearest neighbours from nanoflann, and an information matrix from the normal
// equations.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/graph/pose.h"

namespace cairn {

struct IcpOptions {
  double max_correspondence_distance_m = 0.05;  // d_max, metres, > 0
  int max_iterations = 30;                      // association rounds, >= 1
  // Stop when an association round moves the pose less than both (or the associations repeat);
  // metres and radians, >= 0.
  double translation_tolerance_m = 1e-5;
  double rotation_tolerance_rad = 1e-5;
  // k nearest target points for each normal (PCA), >= 3. The normals' noise falls as ~1/k: with 12
  // neighbours a plane sampled every 7 mm with 1 mm noise has ~3 degree normal errors.
  int normal_neighbours = 12;
  // Target points on the boundary of the target surface (the image border, the rim of a depth
  // shadow or of missing depth) get no normal, so no source point is associated with them. With
  // partial overlap, the source points outside the target's view would otherwise all be pulled to
  // the target's border points, a one-sided force that biases the pose in proportion to the
  // non-overlapping part (a rotation error that grows with the baseline). A point is on the
  // boundary when the centroid of its normal_neighbours, within their plane, is off the point by
  // more than this fraction (>= 0) of their RMS in-plane radius: on a regular sampling ~0.1 inside,
  // ~0.5 on a straight border, more in a corner; the test assumes the target is sampled on a grid
  // (a depth image's pixels, as the odometry's clouds are): on randomly scattered points many inner
  // points fail it, so it is off by default (0 keeps every point; the odometry uses 0.3,
  // OdometryOptions::icp).
  double boundary_ratio = 0.0;
  // Robust weighting (Huber, by iteratively reweighted least squares): residuals beyond huber_k
  // robust standard deviations of the association round (1.4826 x the median absolute residual)
  // weigh as |r|, not r^2, so depth outliers within d_max (mixed pixels at depth edges,
  // mis-decoded fringes) do not pull the pose. >= 0; 0: plain least squares.
  double huber_k = 0.0;
  // Weigh each pair by the inverse of its depth noise variance, depth noise ~ z^2 in both views
  // (structured light, Kinect-type triangulation): var ~ (z_source^4 + z_target^4) / 2 with z the
  // points' third coordinates in their own clouds (camera frames), 1 at 1 m; min_sigma_m and
  // rmse_m then refer to a point at 1 m. false: all pairs weigh the same.
  bool depth_noise_weighting = false;
  int min_correspondences = 12;  // >= 6; fewer at the solution: not converged
  // A direction is unconstrained (aperture problem, seed 002 Sect. 4.2.2) when its eigenvalue of
  // the unit-free Hessian (IcpResult::normalized_eigenvalues) is below this fraction of the largest
  // (in [0, 1)); the Gauss-Newton step leaves such directions at the guess. A plane's in-plane
  // eigenvalues are not zero but the mean squared error of the normals (~3e-3 in the example above,
  // ~1e-2 with 8 neighbours), so the ratio must sit above that; three orthogonal planes give ~0.25.
  double degeneracy_ratio = 0.03;
  // Floor of the residual standard deviation used for the information, metres, > 0 (sensor noise).
  double min_sigma_m = 0.002;
  // Use at most this many source points (>= 0); 0 uses all. Of n finite source points, those at
  // floor(k n / max_source_points), k = 0 .. max_source_points - 1, in input order: deterministic
  // and evenly spread over a depth image's rows. The cost of ICP is about linear in the source
  // points; the information counts only the points used (about max_source_points / n of it).
  int max_source_points = 0;
};

enum class IcpTermination {
  kConverged,              // the step fell below both tolerances, or the associations repeated
  kNoFinitePoints,         // the source or the target has no finite point
  kTooFewCorrespondences,  // fewer than min_correspondences within the distance
  kMaxIterations,          // max_iterations came first (the pose is the last iterate)
};
const char* ToString(IcpTermination termination);

struct IcpResult {
  IcpTermination termination = IcpTermination::kNoFinitePoints;
  Pose3 T_target_source;    // target_point ~ T_target_source * source_point
  int iterations = 0;       // association rounds, each solved to convergence by Gauss-Newton
  int correspondences = 0;  // at the solution
  double rmse_m = 0.0;      // point-to-plane residual RMS at the solution
  // Information of T_target_source in graph/'s tangent order [translation, rotation]: J^T J /
  // sigma^2 at the solution (sigma from the residuals, at least min_sigma_m). The tangent is the
  // right perturbation T_target_source * Pose3(Exp(omega), dt), [dt, omega] in the source frame:
  // the error the backend weighs for an edge from the target pose to the source pose. When
  // `degenerate`, the unconstrained directions (left at the guess) get zero information instead of
  // the little the normals' noise puts into J^T J there.
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  // Eigenvalues of the Hessian J^T J in the tangent above, ascending (units m^-2 and rad^-2 mixed).
  Eigen::Matrix<double, 6, 1> hessian_eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  // Eigenvalues of J^T J / correspondences in a unit-free tangent (translation of the source
  // centroid, rotation about it times the source's RMS radius: both point displacements),
  // ascending; ~1 for a direction every residual sees fully, ~0 for one none sees. `degenerate`
  // when the smallest is below degeneracy_ratio of the largest.
  Eigen::Matrix<double, 6, 1> normalized_eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  bool degenerate = false;
  // The direction the residuals see least: the unit eigenvector of the smallest normalized
  // eigenvalue in the unit-free tangent above ([translation of the source centroid, rotation times
  // the RMS radius], source frame). When `degenerate`, the direction the surfaces leave open (a
  // plane: a translation in it; a cylinder: a rotation about its axis). DescribeDirection names it.
  Eigen::Matrix<double, 6, 1> weakest_direction = Eigen::Matrix<double, 6, 1>::Zero();
  std::string message;  // why it did not converge ("" when it did)

  bool converged() const { return termination == IcpTermination::kConverged; }
};

/// "translation along (x, y, z)" or "rotation about (x, y, z)" for a weakest_direction (the larger
/// of its two parts; the axis a unit vector in the source frame, two decimals).
std::string DescribeDirection(const Eigen::Matrix<double, 6, 1>& unit_free_direction);

class PointToPlaneTarget;
namespace internal {
class PointToPlaneSurface;  // icp_point_to_plane.cpp
const PointToPlaneSurface* SurfaceOf(const PointToPlaneTarget& target);
}  // namespace internal

/// A target cloud prepared for point-to-plane ICP against many sources (the odometry registers
/// every frame to the same keyframe): a kd-tree over its finite points, built on construction, and
/// their PCA normals (normal_neighbours nearest points), each computed on its first use and kept
/// for the next source. Aligning to a prepared target gives exactly the result of aligning to its
/// points; the first alignments pay for the normals they touch, the later ones mostly not.
///
/// Thread safety: the const interface, AlignPointToPlane with this target included, may be used
/// from several threads at once (a normal is stored once, by the thread that first claims it;
/// others meanwhile compute their own copy). Moving or assigning is not thread-safe. Movable, not
/// copyable; a moved-from target is empty.
class PointToPlaneTarget {
 public:
  /// Non-finite points are dropped. boundary_ratio: see IcpOptions. Throws InputError when
  /// normal_neighbours < 3 or boundary_ratio < 0.
  explicit PointToPlaneTarget(std::vector<Eigen::Vector3d> points,
                              int normal_neighbours = IcpOptions().normal_neighbours,
                              double boundary_ratio = IcpOptions().boundary_ratio);
  PointToPlaneTarget(PointToPlaneTarget&&) noexcept;
  PointToPlaneTarget& operator=(PointToPlaneTarget&&) noexcept;
  ~PointToPlaneTarget();

  std::size_t size() const;  // finite points
  bool empty() const { return size() == 0; }
  int normal_neighbours() const;  // 0 when moved from

 private:
  friend const internal::PointToPlaneSurface* internal::SurfaceOf(const PointToPlaneTarget& target);
  std::unique_ptr<const internal::PointToPlaneSurface> surface_;
};

/// Aligns `source` to `target` from `T_target_source_guess`. Normals are estimated on the target
/// with target.normal_neighbours() (options.normal_neighbours is not used). Non-finite source
/// points are skipped. Never throws on degenerate data (reports it); an empty cloud gives
/// converged = false. Throws InputError for invalid options.
IcpResult AlignPointToPlane(const std::vector<Eigen::Vector3d>& source,
                            const PointToPlaneTarget& target, const Pose3& T_target_source_guess,
                            const IcpOptions& options = {});

/// As above with a target prepared for this call only (PointToPlaneTarget(target,
/// options.normal_neighbours, options.boundary_ratio)): prepare it once instead when aligning many
/// sources to one target.
IcpResult AlignPointToPlane(const std::vector<Eigen::Vector3d>& source,
                            const std::vector<Eigen::Vector3d>& target,
                            const Pose3& T_target_source_guess, const IcpOptions& options = {});

}  // namespace cairn
