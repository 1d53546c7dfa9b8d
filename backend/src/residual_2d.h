#pragma once
// Relative-pose residuals between two SE(2) poses: templated functors (the reference, usable with
// Ceres autodiff) and cost functions with analytic Jacobians (what the optimiser uses). 2D graphs
// are solved natively: parameter block per pose (3 doubles) [x, y, theta] = T_world_pose,
// Euclidean; theta is free and wrapped only when written back.

#include <cmath>

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "cairn/graph/pose.h"

namespace cairn::internal {

template <typename T>
T WrapAngleJet(const T& angle) {
  using std::floor;
  const T two_pi(2.0 * M_PI);
  return angle - two_pi * floor((angle + T(M_PI)) / two_pi);
}

// kDefault (= kG2o in 2D): r = U [ R(th~)^T (R(th_i)^T (t_j - t_i) - t~) ; wrap(th_j - th_i - th~)
// ].
class RelativePose2Residual {
 public:
  static constexpr int kResiduals = 3;

  RelativePose2Residual(const Pose2& T_i_j_measured, const Eigen::Matrix3d& sqrt_info)
      : measured_(T_i_j_measured), sqrt_info_(sqrt_info) {}

  template <typename T>
  bool operator()(const T* const pose_i, const T* const pose_j, T* residual_ptr) const {
    using std::cos;
    using std::sin;
    const T dx = pose_j[0] - pose_i[0];
    const T dy = pose_j[1] - pose_i[1];
    const T ci = cos(pose_i[2]), si = sin(pose_i[2]);
    // R(th_i)^T (t_j - t_i) - t~
    const T ux = ci * dx + si * dy - T(measured_.translation.x());
    const T uy = -si * dx + ci * dy - T(measured_.translation.y());
    const double cm = std::cos(measured_.theta), sm = std::sin(measured_.theta);
    Eigen::Matrix<T, 3, 1> e;
    e << T(cm) * ux + T(sm) * uy, T(-sm) * ux + T(cm) * uy,
        WrapAngleJet(pose_j[2] - pose_i[2] - T(measured_.theta));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> residual(residual_ptr);
    residual = sqrt_info_.template cast<T>() * e;
    return true;
  }

 private:
  Pose2 measured_;
  Eigen::Matrix3d sqrt_info_;
};

// kSeSync in 2D: r = [ sqrt(kappa) vec(R_j - R_i R~) ; sqrt(tau) (t_j - t_i - R_i t~) ] (6
// entries).
class ChordalPose2Residual {
 public:
  static constexpr int kResiduals = 6;

  ChordalPose2Residual(const Pose2& T_i_j_measured, double kappa, double tau)
      : measured_(T_i_j_measured), sqrt_kappa_(std::sqrt(kappa)), sqrt_tau_(std::sqrt(tau)) {}

  template <typename T>
  bool operator()(const T* const pose_i, const T* const pose_j, T* r) const {
    using std::cos;
    using std::sin;
    const T ci = cos(pose_i[2]), si = sin(pose_i[2]);
    const T cj = cos(pose_j[2]), sj = sin(pose_j[2]);
    const double cm = std::cos(measured_.theta), sm = std::sin(measured_.theta);
    // R_i R~ = R(th_i + th~): [[c, -s], [s, c]]
    const T c = ci * T(cm) - si * T(sm);
    const T s = si * T(cm) + ci * T(sm);
    const T k(sqrt_kappa_);
    r[0] = k * (cj - c);   // (0,0)
    r[1] = k * (sj - s);   // (1,0)
    r[2] = k * (-sj + s);  // (0,1)
    r[3] = k * (cj - c);   // (1,1)
    const T tx = T(measured_.translation.x()), ty = T(measured_.translation.y());
    r[4] = T(sqrt_tau_) * (pose_j[0] - pose_i[0] - (ci * tx - si * ty));
    r[5] = T(sqrt_tau_) * (pose_j[1] - pose_i[1] - (si * tx + ci * ty));
    return true;
  }

 private:
  Pose2 measured_;
  double sqrt_kappa_;
  double sqrt_tau_;
};

// RelativePose2Residual with analytic Jacobians, as plain arithmetic: what both RelativePose2Cost
// (the Ceres engine) and the sparse Levenberg-Marquardt engine evaluate, so the two minimise the
// same function to the last bit. With u = R(th_i)^T (t_j - t_i):
//   d e_t / dt_j = R~^T R_i^T = -d e_t / dt_i,  d e_t / dth_i = R~^T [u_y, -u_x],
//   d e_th / dth_j = 1 = -d e_th / dth_i (the wrap is piecewise constant); then r = U e.
class RelativePose2Error {
 public:
  using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

  RelativePose2Error(const Pose2& T_i_j_measured, const Eigen::Matrix3d& sqrt_info)
      : measured_(T_i_j_measured),
        cos_measured_(std::cos(T_i_j_measured.theta)),
        sin_measured_(std::sin(T_i_j_measured.theta)),
        sqrt_info_(sqrt_info) {}

  // Weighted residual r (3) of poses [x, y, theta]; d r / d pose_i and d r / d pose_j (3 x 3,
  // row-major) when the pointers are not null.
  void Evaluate(const double* pose_i, const double* pose_j, double* residuals, double* jacobian_i,
                double* jacobian_j) const {
    // The same operations as RelativePose2Residual::operator()<double>.
    const double dx = pose_j[0] - pose_i[0];
    const double dy = pose_j[1] - pose_i[1];
    const double ci = std::cos(pose_i[2]), si = std::sin(pose_i[2]);
    const double ux = ci * dx + si * dy - measured_.translation.x();
    const double uy = -si * dx + ci * dy - measured_.translation.y();
    const double cm = cos_measured_, sm = sin_measured_;
    Eigen::Vector3d e;
    e << cm * ux + sm * uy, -sm * ux + cm * uy,
        WrapAngleJet(pose_j[2] - pose_i[2] - measured_.theta);
    Eigen::Map<Eigen::Vector3d> residual(residuals);
    residual = sqrt_info_ * e;
    if (jacobian_i == nullptr && jacobian_j == nullptr) return;

    // B = R~^T R_i^T = R(th_i + th~)^T.
    const double c = cm * ci - sm * si, s = cm * si + sm * ci;
    Eigen::Matrix3d J_j;  // d e / d pose_j
    J_j << c, s, 0.0,     //
        -s, c, 0.0,       //
        0.0, 0.0, 1.0;
    // d u / dth_i = [-s_i dx + c_i dy, -c_i dx - s_i dy] = [u_y + t~_y, -(u_x + t~_x)].
    const double dux = uy + measured_.translation.y();
    const double duy = -(ux + measured_.translation.x());
    if (jacobian_i != nullptr) {
      Eigen::Matrix3d J_i = -J_j;
      J_i(0, 2) = cm * dux + sm * duy;
      J_i(1, 2) = -sm * dux + cm * duy;
      Eigen::Map<RowMajor3>(jacobian_i).noalias() = sqrt_info_ * J_i;
    }
    if (jacobian_j != nullptr) Eigen::Map<RowMajor3>(jacobian_j).noalias() = sqrt_info_ * J_j;
  }

 private:
  Pose2 measured_;
  double cos_measured_;
  double sin_measured_;
  Eigen::Matrix3d sqrt_info_;
};

// RelativePose2Error as a Ceres cost function.
class RelativePose2Cost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  RelativePose2Cost(const Pose2& T_i_j_measured, const Eigen::Matrix3d& sqrt_info)
      : error_(T_i_j_measured, sqrt_info) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    error_.Evaluate(parameters[0], parameters[1], residuals,
                    jacobians != nullptr ? jacobians[0] : nullptr,
                    jacobians != nullptr ? jacobians[1] : nullptr);
    return true;
  }

 private:
  RelativePose2Error error_;
};

// ChordalPose2Residual with analytic Jacobians (derivatives of the cosines and sines).
class ChordalPose2Cost final : public ceres::SizedCostFunction<6, 3, 3> {
 public:
  ChordalPose2Cost(const Pose2& T_i_j_measured, double kappa, double tau)
      : measured_(T_i_j_measured),
        cos_measured_(std::cos(T_i_j_measured.theta)),
        sin_measured_(std::sin(T_i_j_measured.theta)),
        sqrt_kappa_(std::sqrt(kappa)),
        sqrt_tau_(std::sqrt(tau)) {}

  bool Evaluate(double const* const* parameters, double* r, double** jacobians) const override {
    const double* pose_i = parameters[0];
    const double* pose_j = parameters[1];
    const double ci = std::cos(pose_i[2]), si = std::sin(pose_i[2]);
    const double cj = std::cos(pose_j[2]), sj = std::sin(pose_j[2]);
    const double cm = cos_measured_, sm = sin_measured_;
    const double c = ci * cm - si * sm;
    const double s = si * cm + ci * sm;
    const double k = sqrt_kappa_, w = sqrt_tau_;
    r[0] = k * (cj - c);
    r[1] = k * (sj - s);
    r[2] = k * (-sj + s);
    r[3] = k * (cj - c);
    const double tx = measured_.translation.x(), ty = measured_.translation.y();
    const double rtx = ci * tx - si * ty, rty = si * tx + ci * ty;  // R_i t~
    r[4] = w * (pose_j[0] - pose_i[0] - rtx);
    r[5] = w * (pose_j[1] - pose_i[1] - rty);
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) {
      double* J = jacobians[0];  // 6 x 3, row-major; d c / dth_i = -s, d s / dth_i = c
      const double rows[6][3] = {{0.0, 0.0, k * s}, {0.0, 0.0, -k * c}, {0.0, 0.0, k * c},
                                 {0.0, 0.0, k * s}, {-w, 0.0, w * rty}, {0.0, -w, -w * rtx}};
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 3; ++b) J[3 * a + b] = rows[a][b];
    }
    if (jacobians[1] != nullptr) {
      double* J = jacobians[1];
      const double rows[6][3] = {{0.0, 0.0, -k * sj}, {0.0, 0.0, k * cj}, {0.0, 0.0, -k * cj},
                                 {0.0, 0.0, -k * sj}, {w, 0.0, 0.0},      {0.0, w, 0.0}};
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 3; ++b) J[3 * a + b] = rows[a][b];
    }
    return true;
  }

 private:
  Pose2 measured_;
  double cos_measured_;
  double sin_measured_;
  double sqrt_kappa_;
  double sqrt_tau_;
};

}  // namespace cairn::internal
