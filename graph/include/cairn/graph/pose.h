#pragma once
// Rigid-body poses in 3D and 2D.
//
// Naming: a pose T_a_b maps points from frame b into frame a (p_a = T_a_b * p_b), so that
// T_a_c = T_a_b * T_b_c. A trajectory stores T_world_body; a constraint stores T_from_to.
//
// Tangent order (used by every information and covariance matrix in Cairn, the g2o order):
//   Pose3: [translation (x, y, z), rotation (rx, ry, rz)]   -> 6x6 matrices
//   Pose2: [translation (x, y), rotation theta]             -> 3x3 matrices

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cairn {

struct Pose3 {
  static constexpr int kTangentDim = 6;
  static constexpr int kDimension = 3;

  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit quaternion
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();         // metres

  Pose3() = default;
  Pose3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : rotation(q), translation(t) {}

  static Pose3 Identity() { return Pose3(); }
  // From a rotation vector (axis * angle, radians) and a translation.
  static Pose3 FromRotationVector(const Eigen::Vector3d& rotation_vector, const Eigen::Vector3d& t);

  Pose3 inverse() const;
  // T_a_c = T_a_b * T_b_c.
  Pose3 operator*(const Pose3& T_b_c) const;
  // p_a = T_a_b * p_b.
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_b) const;
  Eigen::Matrix4d matrix() const;
  Eigen::Matrix3d rotation_matrix() const { return rotation.toRotationMatrix(); }
  // Rotation angle in [0, pi] (radians).
  double angle() const;
};

struct Pose2 {
  static constexpr int kTangentDim = 3;
  static constexpr int kDimension = 2;

  Eigen::Vector2d translation = Eigen::Vector2d::Zero();  // metres
  double theta = 0.0;                                     // radians, kept in (-pi, pi]

  Pose2() = default;
  Pose2(double x, double y, double angle);

  static Pose2 Identity() { return Pose2(); }

  Pose2 inverse() const;
  Pose2 operator*(const Pose2& T_b_c) const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& p_b) const;
  Eigen::Matrix2d rotation_matrix() const;
  double angle() const;  // |theta|
  // The planar pose as a 3D pose (rotation about z, z = 0).
  Pose3 ToPose3() const;
};

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle);

}  // namespace cairn
