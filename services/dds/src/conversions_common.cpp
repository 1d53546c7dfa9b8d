// Headers, points and poses (conversions.h), and the field checks of field_check.h.

#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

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

Pose3 UncheckedPoseFromIdl(const msg::Pose& pose) {
  const msg::Quaternion& q = pose.orientation;
  return Pose3(Eigen::Quaterniond(q.w, q.x, q.y, q.z),
               Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z));
}

std::string IdlField(const std::string& record_field) {
  static const std::pair<const char*, const char*> kRenames[] = {
      {"T_world_keyframe", "pose_world_keyframe"},
      {"T_from_to", "pose_from_to"},
      {"translation", "position"},
      {"rotation", "orientation"},
      {"to", "to_keyframe_id"}};
  std::string out;
  std::size_t begin = 0;
  while (begin <= record_field.size()) {
    std::size_t end = record_field.find('.', begin);
    if (end == std::string::npos) end = record_field.size();
    std::string part = record_field.substr(begin, end - begin);
    for (const auto& [from, to] : kRenames)
      if (part == from) part = to;
    out += (begin == 0 ? "" : ".") + part;
    begin = end + 1;
  }
  return out;
}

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
  Pose3 out = internal::UncheckedPoseFromIdl(pose);
  check.Check(ValidatePose(out, field));
  out.rotation.normalize();
  return out;
}

}  // namespace cairn::dds
