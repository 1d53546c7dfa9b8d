#pragma once
// Relative-pose residuals between two SE(3) poses: templated functors (the reference, usable with
// Ceres autodiff) and cost functions with analytic Jacobians (what the optimiser uses).
//
// Parameter block per pose (7 doubles): [tx, ty, tz, qx, qy, qz, qw] = T_world_pose, the quaternion
// in Eigen's storage order (EigenQuaternionManifold on the last four). See objective.h for the
// three objectives; every residual here is already weighted, so the objective is the plain sum of
// squares (twice Ceres' cost).
//
// Analytic Jacobians. Ceres perturbs a pose as t <- t + dt, q <- exp(dq) * q with
// exp(dq) = [cos|dq|, sin|dq| dq/|dq|], i.e. R <- Exp(2 dq) R (a rotation of twice the angle, in
// the world frame), and multiplies the Jacobian w.r.t. the 7 ambient parameters by the manifold's
// PlusJacobian P = d(t, q)/d(dt, dq) (7 x 6). The cost functions below derive the tangent Jacobian
// J_tan = d r / d(dt, dq) in closed form and return the ambient Jacobian J_tan diag(I, Pq^T) with
// Pq the quaternion block of P (4 x 3): Pq^T Pq = |q|^2 I = I, so Ceres' product gives back J_tan.

#include <cmath>

#include <ceres/rotation.h>
#include <ceres/sized_cost_function.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cairn/backend/objective.h"
#include "cairn/graph/pose.h"

namespace cairn::internal {

// A 7-double parameter block [t, q(x, y, z, w)] seen as T_world_pose.
template <typename T>
struct PoseBlock {
  explicit PoseBlock(const T* p) : t_world(p), q_world(p + 3) {}
  Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_world;
  Eigen::Map<const Eigen::Quaternion<T>> q_world;
};

// kDefault and kG2o: r = U [ R~^T (R_i^T (t_j - t_i) - t~) ; rot(q~^-1 q_i^-1 q_j) ], with rot the
// rotation vector (full angle, kDefault) or q.vec with w >= 0 (half angle, kG2o).
class RelativePose3Residual {
 public:
  static constexpr int kResiduals = 6;

  RelativePose3Residual(const Pose3& T_i_j_measured, const Eigen::Matrix<double, 6, 6>& sqrt_info,
                        bool half_angle)
      : q_measured_inv_(T_i_j_measured.rotation.conjugate()),
        t_measured_(T_i_j_measured.translation),
        sqrt_info_(sqrt_info),
        half_angle_(half_angle) {}

  template <typename T>
  bool operator()(const T* const pose_i, const T* const pose_j, T* residual_ptr) const {
    const PoseBlock<T> i(pose_i), j(pose_j);

    const Eigen::Quaternion<T> q_i_w = i.q_world.conjugate();
    const Eigen::Quaternion<T> q_i_j = q_i_w * j.q_world;
    const Eigen::Matrix<T, 3, 1> t_i_j = q_i_w * (j.t_world - i.t_world);
    const Eigen::Quaternion<T> q_m_inv = q_measured_inv_.template cast<T>();
    // The error pose Z^-1 * (X_i^-1 X_j).
    const Eigen::Quaternion<T> q_err = q_m_inv * q_i_j;
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = q_m_inv * (t_i_j - t_measured_.template cast<T>());
    if (half_angle_) {
      const T sign = q_err.w() < T(0) ? T(-1) : T(1);
      e.template tail<3>() = sign * q_err.vec();
    } else {
      const T q_wxyz[4] = {q_err.w(), q_err.x(), q_err.y(), q_err.z()};
      T angle_axis[3];
      ceres::QuaternionToAngleAxis(q_wxyz, angle_axis);
      e.template tail<3>() << angle_axis[0], angle_axis[1], angle_axis[2];
    }
    Eigen::Map<Eigen::Matrix<T, 6, 1>> residual(residual_ptr);
    residual = sqrt_info_.template cast<T>() * e;
    return true;
  }

 private:
  Eigen::Quaterniond q_measured_inv_;
  Eigen::Vector3d t_measured_;
  Eigen::Matrix<double, 6, 6> sqrt_info_;
  bool half_angle_;
};

// kSeSync: r = [ sqrt(kappa) vec(R_j - R_i R~) ; sqrt(tau) (t_j - t_i - R_i t~) ]  (12 entries).
class ChordalPose3Residual {
 public:
  static constexpr int kResiduals = 12;

  ChordalPose3Residual(const Pose3& T_i_j_measured, double kappa, double tau)
      : R_measured_(T_i_j_measured.rotation.toRotationMatrix()),
        t_measured_(T_i_j_measured.translation),
        sqrt_kappa_(std::sqrt(kappa)),
        sqrt_tau_(std::sqrt(tau)) {}

  template <typename T>
  bool operator()(const T* const pose_i, const T* const pose_j, T* residual_ptr) const {
    const PoseBlock<T> i(pose_i), j(pose_j);
    const Eigen::Matrix<T, 3, 3> R_i = i.q_world.toRotationMatrix();
    const Eigen::Matrix<T, 3, 3> R_j = j.q_world.toRotationMatrix();
    const Eigen::Matrix<T, 3, 3> R_diff = R_j - R_i * R_measured_.template cast<T>();
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) residual_ptr[3 * c + r] = T(sqrt_kappa_) * R_diff(r, c);
    const Eigen::Matrix<T, 3, 1> t_diff =
        j.t_world - i.t_world - R_i * t_measured_.template cast<T>();
    for (int k = 0; k < 3; ++k) residual_ptr[9 + k] = T(sqrt_tau_) * t_diff(k);
    return true;
  }

 private:
  Eigen::Matrix3d R_measured_;
  Eigen::Vector3d t_measured_;
  double sqrt_kappa_;
  double sqrt_tau_;
};

// [v]_x, the cross-product matrix: [v]_x w = v x w.
inline Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// Writes the ambient Jacobian (R x 7, row-major) [J_t, J_q Pq(q)^T] of a pose block from the
// tangent Jacobians J_t = d r / dt and J_q = d r / dq (R x 3 each); q = (x, y, z, w).
template <int R>
void WriteAmbientJacobian(const Eigen::Matrix<double, R, 3>& J_t,
                          const Eigen::Matrix<double, R, 3>& J_q, const double* q, double* out) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  // Pq^T (3 x 4), Pq the rows of EigenQuaternionManifold::PlusJacobian.
  Eigen::Matrix<double, 3, 4> P_q_T;
  P_q_T << w, -z, y, -x,  //
      z, w, -x, -y,       //
      -y, x, w, -z;
  Eigen::Map<Eigen::Matrix<double, R, 7, Eigen::RowMajor>> J(out);
  J.template leftCols<3>() = J_t;
  J.template rightCols<4>().noalias() = J_q * P_q_T;
}

// RelativePose3Residual with analytic Jacobians. With A = R~^T R_i^T, d = t_j - t_i and E the error
// rotation R~^T R_i^T R_j:
//   d e_t / dt_j = A,  d e_t / dt_i = -A,  d e_t / dq_i = 2 A [d]_x,  d e_t / dq_j = 0;
//   d e_R / dq_j = K R_j^T = -d e_R / dq_i, with K = 2 Jr^-1(Log E) for the rotation vector and
//   K = s (w I + [v]_x) for s q_E.vec (q_E = (w, v), s = sign w);
// then r = U e.
class RelativePose3Cost final : public ceres::SizedCostFunction<6, 7, 7> {
 public:
  RelativePose3Cost(const Pose3& T_i_j_measured, const Eigen::Matrix<double, 6, 6>& sqrt_info,
                    bool half_angle)
      : q_measured_inv_(T_i_j_measured.rotation.conjugate()),
        t_measured_(T_i_j_measured.translation),
        sqrt_info_(sqrt_info),
        half_angle_(half_angle) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const PoseBlock<double> i(parameters[0]), j(parameters[1]);
    // The same operations as RelativePose3Residual::operator()<double>.
    const Eigen::Quaterniond q_i_w = i.q_world.conjugate();
    const Eigen::Quaterniond q_i_j = q_i_w * j.q_world;
    const Eigen::Vector3d d = j.t_world - i.t_world;
    const Eigen::Vector3d t_i_j = q_i_w * d;
    const Eigen::Quaterniond q_err = q_measured_inv_ * q_i_j;
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = q_measured_inv_ * (t_i_j - t_measured_);
    const double sign = q_err.w() < 0.0 ? -1.0 : 1.0;
    double angle_axis[3] = {0.0, 0.0, 0.0};
    if (half_angle_) {
      e.tail<3>() = sign * q_err.vec();
    } else {
      const double q_wxyz[4] = {q_err.w(), q_err.x(), q_err.y(), q_err.z()};
      ceres::QuaternionToAngleAxis(q_wxyz, angle_axis);
      e.tail<3>() << angle_axis[0], angle_axis[1], angle_axis[2];
    }
    Eigen::Map<Eigen::Matrix<double, 6, 1>> residual(residuals);
    residual = sqrt_info_ * e;
    if (jacobians == nullptr || (jacobians[0] == nullptr && jacobians[1] == nullptr)) return true;

    const Eigen::Matrix3d A = (q_measured_inv_ * q_i_w).toRotationMatrix();
    Eigen::Matrix3d K;
    if (half_angle_) {
      K = sign * (q_err.w() * Eigen::Matrix3d::Identity() + Hat(q_err.vec()));
    } else {
      K = 2.0 *
          InverseRightJacobianSO3(Eigen::Vector3d(angle_axis[0], angle_axis[1], angle_axis[2]));
    }
    const Eigen::Matrix3d K_Rj_T = K * j.q_world.conjugate().toRotationMatrix();
    // d r / dt_j and d r / dq_j; pose i's are -J_t and 2 (U_t A) [d]_x - J_q.
    const Eigen::Matrix<double, 6, 3> U_A = sqrt_info_.leftCols<3>() * A;
    const Eigen::Matrix<double, 6, 3> J_q = sqrt_info_.rightCols<3>() * K_Rj_T;
    if (jacobians[0] != nullptr) {
      const Eigen::Matrix<double, 6, 3> J_t_i = -U_A;
      const Eigen::Matrix<double, 6, 3> J_q_i = 2.0 * U_A * Hat(d) - J_q;
      WriteAmbientJacobian<6>(J_t_i, J_q_i, parameters[0] + 3, jacobians[0]);
    }
    if (jacobians[1] != nullptr) WriteAmbientJacobian<6>(U_A, J_q, parameters[1] + 3, jacobians[1]);
    return true;
  }

  // Jr^-1(phi) = I + [phi]_x / 2 + (1 / theta^2 - (1 + cos theta) / (2 theta sin theta)) [phi]_x^2,
  // theta = |phi| <= pi: d Log(Exp(phi) Exp(psi)) / d psi at psi = 0.
  static Eigen::Matrix3d InverseRightJacobianSO3(const Eigen::Vector3d& phi) {
    const double theta2 = phi.squaredNorm();
    const Eigen::Matrix3d W = Hat(phi);
    double c;
    if (theta2 < 1e-6) {
      c = 1.0 / 12.0 + theta2 * (1.0 / 720.0 + theta2 / 30240.0);
    } else {
      const double theta = std::sqrt(theta2);
      // (1 + cos t) / sin t = cot(t / 2), finite up to t = pi.
      c = 1.0 / theta2 - 0.5 / (theta * std::tan(0.5 * theta));
    }
    return Eigen::Matrix3d::Identity() + 0.5 * W + c * (W * W);
  }

 private:
  Eigen::Quaterniond q_measured_inv_;
  Eigen::Vector3d t_measured_;
  Eigen::Matrix<double, 6, 6> sqrt_info_;
  bool half_angle_;
};

// ChordalPose3Residual with analytic Jacobians: column c of R_j moves by -2 [R_j e_c]_x dq_j,
// column c of R_i R~ by -2 [R_i R~ e_c]_x dq_i, and R_i t~ by -2 [R_i t~]_x dq_i.
class ChordalPose3Cost final : public ceres::SizedCostFunction<12, 7, 7> {
 public:
  ChordalPose3Cost(const Pose3& T_i_j_measured, double kappa, double tau)
      : R_measured_(T_i_j_measured.rotation.toRotationMatrix()),
        t_measured_(T_i_j_measured.translation),
        sqrt_kappa_(std::sqrt(kappa)),
        sqrt_tau_(std::sqrt(tau)) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const PoseBlock<double> i(parameters[0]), j(parameters[1]);
    const Eigen::Matrix3d R_i = i.q_world.toRotationMatrix();
    const Eigen::Matrix3d R_j = j.q_world.toRotationMatrix();
    const Eigen::Matrix3d R_i_m = R_i * R_measured_;
    const Eigen::Matrix3d R_diff = R_j - R_i_m;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) residuals[3 * c + r] = sqrt_kappa_ * R_diff(r, c);
    const Eigen::Vector3d R_i_t = R_i * t_measured_;
    const Eigen::Vector3d t_diff = j.t_world - i.t_world - R_i_t;
    for (int k = 0; k < 3; ++k) residuals[9 + k] = sqrt_tau_ * t_diff(k);
    if (jacobians == nullptr) return true;

    Eigen::Matrix<double, 12, 3> J_t = Eigen::Matrix<double, 12, 3>::Zero();
    Eigen::Matrix<double, 12, 3> J_q;
    J_q.bottomRows<3>().setZero();
    if (jacobians[0] != nullptr) {
      J_t.bottomRows<3>() = -sqrt_tau_ * Eigen::Matrix3d::Identity();
      for (int c = 0; c < 3; ++c)
        J_q.block<3, 3>(3 * c, 0) = (2.0 * sqrt_kappa_) * Hat(R_i_m.col(c));
      J_q.bottomRows<3>() = (2.0 * sqrt_tau_) * Hat(R_i_t);
      WriteAmbientJacobian<12>(J_t, J_q, parameters[0] + 3, jacobians[0]);
    }
    if (jacobians[1] != nullptr) {
      J_t.bottomRows<3>() = sqrt_tau_ * Eigen::Matrix3d::Identity();
      for (int c = 0; c < 3; ++c)
        J_q.block<3, 3>(3 * c, 0) = (-2.0 * sqrt_kappa_) * Hat(R_j.col(c));
      J_q.bottomRows<3>().setZero();
      WriteAmbientJacobian<12>(J_t, J_q, parameters[1] + 3, jacobians[1]);
    }
    return true;
  }

 private:
  Eigen::Matrix3d R_measured_;
  Eigen::Vector3d t_measured_;
  double sqrt_kappa_;
  double sqrt_tau_;
};

}  // namespace cairn::internal
