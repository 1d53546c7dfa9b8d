#pragma once
// How each pose type is laid out as a Ceres parameter block, and the cost function of a constraint
// under each objective. Internal to the backend.

#include <memory>

#include <ceres/manifold.h>
#include <ceres/product_manifold.h>

#include "cairn/backend/objective.h"
#include "cairn/graph/pose_graph.h"
#include "residual_2d.h"
#include "residual_3d.h"
#include "sqrt_information.h"

namespace cairn::internal {

template <class PoseT>
struct PoseParameters;

// SE(3): [tx, ty, tz, qx, qy, qz, qw], manifold R^3 x unit quaternion.
template <>
struct PoseParameters<Pose3> {
  static constexpr int kSize = 7;
  static void Write(const Pose3& pose, double* p) {
    Eigen::Map<Eigen::Vector3d> t(p);
    Eigen::Map<Eigen::Quaterniond> q(p + 3);
    t = pose.translation;
    q = pose.rotation.normalized();
  }
  static Pose3 Read(const double* p) {
    return Pose3(Eigen::Map<const Eigen::Quaterniond>(p + 3).normalized(),
                 Eigen::Map<const Eigen::Vector3d>(p));
  }
  static std::unique_ptr<ceres::Manifold> MakeManifold() {
    using Manifold =
        ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>;
    return std::make_unique<Manifold>(ceres::EuclideanManifold<3>(),
                                      ceres::EigenQuaternionManifold());
  }
  static bool AllFinite(const Pose3& pose) {
    return pose.translation.allFinite() && pose.rotation.coeffs().allFinite();
  }
};

// SE(2): [x, y, theta], Euclidean (theta wrapped inside the residuals).
template <>
struct PoseParameters<Pose2> {
  static constexpr int kSize = 3;
  static void Write(const Pose2& pose, double* p) {
    p[0] = pose.translation.x();
    p[1] = pose.translation.y();
    p[2] = pose.theta;
  }
  static Pose2 Read(const double* p) { return Pose2(p[0], p[1], p[2]); }
  static std::unique_ptr<ceres::Manifold> MakeManifold() { return nullptr; }
  static bool AllFinite(const Pose2& pose) {
    return pose.translation.allFinite() && std::isfinite(pose.theta);
  }
};

// The weighted residual of one constraint, as a Ceres cost function with analytic Jacobians (the
// templated functors in residual_*.h are their autodiff reference). `repaired` is set when the
// information matrix was indefinite and had to be clamped.
inline std::unique_ptr<ceres::CostFunction> MakeCostFunction(const Constraint3& c,
                                                             ObjectiveKind kind, bool* repaired) {
  if (kind == ObjectiveKind::kSeSync) {
    *repaired = false;
    const double kappa = RotationPrecision3(c.information.block<3, 3>(3, 3));
    const double tau = TranslationPrecision<3>(c.information.block<3, 3>(0, 0));
    return std::make_unique<ChordalPose3Cost>(c.T_from_to, kappa, tau);
  }
  const auto sqrt_info = ComputeSqrtInformation<6>(c.information);
  *repaired = sqrt_info.repaired;
  return std::make_unique<RelativePose3Cost>(c.T_from_to, sqrt_info.U, kind == ObjectiveKind::kG2o);
}

inline std::unique_ptr<ceres::CostFunction> MakeCostFunction(const Constraint2& c,
                                                             ObjectiveKind kind, bool* repaired) {
  if (kind == ObjectiveKind::kSeSync) {
    *repaired = false;
    const double kappa = c.information(2, 2);
    const double tau = TranslationPrecision<2>(c.information.block<2, 2>(0, 0));
    return std::make_unique<ChordalPose2Cost>(c.T_from_to, kappa, tau);
  }
  const auto sqrt_info = ComputeSqrtInformation<3>(c.information);
  *repaired = sqrt_info.repaired;
  return std::make_unique<RelativePose2Cost>(c.T_from_to, sqrt_info.U);
}

}  // namespace cairn::internal
