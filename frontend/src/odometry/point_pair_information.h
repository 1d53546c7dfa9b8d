#pragma once
// Information of a rigid transform estimated from 3D point pairs. Internal.
//
// For T_reference_current with the backend's right perturbation (backend/residual_3d.h:
// t' = t + R dt, R' = R Exp(dr)), a current-frame point p moves by R (dt - [p]x dr), so each pair
// contributes J^T J with J = [I, -[p]x] (R drops out), divided by sigma^2; order [t, R].
#include <vector>

#include <Eigen/Core>

namespace cairn::internal {

inline Eigen::Matrix<double, 6, 6> PointPairInformation(
    const std::vector<Eigen::Vector3d>& points_current, double sigma_m) {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  for (const Eigen::Vector3d& p : points_current) {
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>().setIdentity();
    J.rightCols<3>() << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;  // -[p]x
    H += J.transpose() * J;
  }
  return H / (sigma_m * sigma_m);
}

}  // namespace cairn::internal
