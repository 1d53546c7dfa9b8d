// Headers, points and poses (conversions.h), and the field checks of field_check.h.

#include <cmath>
#include <limits>
#include <sstream>

#include "cairn/dds/conversions.h"
#include "field_check.h"

namespace cairn::dds {
namespace internal {

double FieldCheck::Finite(double value, const std::string& field) const {
  if (!std::isfinite(value)) {
    std::ostringstream problem;
    problem << "not finite (" << value << ")";
    Fail(field, problem.str());
  }
  return value;
}

Eigen::Vector3d FieldCheck::Finite(const msg::Point& p, const std::string& field) const {
  return {Finite(p.x, field + ".x"), Finite(p.y, field + ".y"), Finite(p.z, field + ".z")};
}

Eigen::Vector3d FieldCheck::Finite(const msg::Vector3& v, const std::string& field) const {
  return {Finite(v.x, field + ".x"), Finite(v.y, field + ".y"), Finite(v.z, field + ".z")};
}

Header FieldCheck::HeaderFrom(const msg::Header& header) const {
  if (header.stamp.nanosec >= 1000000000u)
    Fail("header.stamp.nanosec", std::to_string(header.stamp.nanosec) + " is not below 1e9");
  return Header{Stamp{header.stamp.sec, header.stamp.nanosec}, String(header.frame_id)};
}

msg::Header HeaderToIdl(const Header& header) {
  msg::Header out{};
  out.stamp.sec = header.stamp.sec;
  out.stamp.nanosec = header.stamp.nanosec;
  out.frame_id = Borrow(header.frame_id);
  return out;
}

msg::Header HeaderToIdl(double stamp_seconds, const char* frame_id) {
  const Stamp stamp = Stamp::FromSeconds(stamp_seconds);
  msg::Header out{};
  out.stamp.sec = stamp.sec;
  out.stamp.nanosec = stamp.nanosec;
  out.frame_id = const_cast<char*>(frame_id);  // never written through
  return out;
}

SequenceNumber FieldCheck::Sequence(std::uint64_t value, const std::string& field) const {
  if (value > static_cast<std::uint64_t>(std::numeric_limits<SequenceNumber>::max()))
    Fail(field, std::to_string(value) + " exceeds 2^63 - 1");
  return static_cast<SequenceNumber>(value);
}

msg::Point PointToIdl(const Eigen::Vector3d& p) { return msg::Point{p.x(), p.y(), p.z()}; }

msg::Vector3 Vector3ToIdl(const Eigen::Vector3d& v) { return msg::Vector3{v.x(), v.y(), v.z()}; }

}  // namespace internal

msg::Pose ToIdl(const Pose3& pose) {
  msg::Pose out{};
  out.position = internal::PointToIdl(pose.translation);
  const Eigen::Quaterniond& q = pose.rotation;
  out.orientation = msg::Quaternion{q.x(), q.y(), q.z(), q.w()};
  return out;
}

Pose3 PoseFromIdl(const msg::Pose& pose, const char* message, const std::string& field) {
  const internal::FieldCheck check(message);
  const Eigen::Vector3d t = check.Finite(pose.position, field + ".position");
  const std::string q_field = field + ".orientation";
  const msg::Quaternion& m = pose.orientation;
  const Eigen::Quaterniond q(check.Finite(m.w, q_field + ".w"), check.Finite(m.x, q_field + ".x"),
                             check.Finite(m.y, q_field + ".y"), check.Finite(m.z, q_field + ".z"));
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kUnitQuaternionTolerance)) {
    std::ostringstream problem;
    problem << "not a unit quaternion (norm " << norm << ", tolerance " << kUnitQuaternionTolerance
            << ")";
    check.Fail(q_field, problem.str());
  }
  return Pose3(q.normalized(), t);
}

}  // namespace cairn::dds
