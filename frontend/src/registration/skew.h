#pragma once
// The cross-product matrix of a 3-vector, for the Gauss-Newton Jacobians of the registrations
// (icp_point_to_plane.cpp, reprojection_refinement.cpp). Internal.
#include <Eigen/Core>

namespace cairn::internal {

/// [v]x: Skew(v) * w == v.cross(w).
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace cairn::internal
