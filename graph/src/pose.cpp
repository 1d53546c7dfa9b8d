#include "cairn/graph/pose.h"

#include <cmath>

namespace cairn {

Pose3 Pose3::FromRotationVector(const Eigen::Vector3d& rotation_vector, const Eigen::Vector3d& t) {
  const double angle = rotation_vector.norm();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (angle > 0.0) q = Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation_vector / angle));
  return Pose3(q, t);
}

Pose3 Pose3::inverse() const {
  const Eigen::Quaterniond q_inv = rotation.conjugate();
  return Pose3(q_inv, -(q_inv * translation));
}

Pose3 Pose3::operator*(const Pose3& T_b_c) const {
  Eigen::Quaterniond q = rotation * T_b_c.rotation;
  q.normalize();
  return Pose3(q, translation + rotation * T_b_c.translation);
}

Eigen::Vector3d Pose3::operator*(const Eigen::Vector3d& p_b) const {
  return rotation * p_b + translation;
}

Eigen::Matrix4d Pose3::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation.toRotationMatrix();
  m.topRightCorner<3, 1>() = translation;
  return m;
}

double Pose3::angle() const {
  // Robust for small angles: 2 atan2(|v|, |w|).
  return 2.0 * std::atan2(rotation.vec().norm(), std::abs(rotation.w()));
}

double WrapAngle(double angle) {
  double a = std::remainder(angle, 2.0 * M_PI);  // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

Pose2::Pose2(double x, double y, double angle) : translation(x, y), theta(WrapAngle(angle)) {}

Eigen::Matrix2d Pose2::rotation_matrix() const {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Pose2 Pose2::inverse() const {
  const Eigen::Vector2d t = -(rotation_matrix().transpose() * translation);
  return Pose2(t.x(), t.y(), -theta);
}

Pose2 Pose2::operator*(const Pose2& T_b_c) const {
  const Eigen::Vector2d t = translation + rotation_matrix() * T_b_c.translation;
  return Pose2(t.x(), t.y(), theta + T_b_c.theta);
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p_b) const {
  return rotation_matrix() * p_b + translation;
}

double Pose2::angle() const { return std::abs(theta); }

Pose3 Pose2::ToPose3() const {
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ())),
               Eigen::Vector3d(translation.x(), translation.y(), 0.0));
}

}  // namespace cairn
