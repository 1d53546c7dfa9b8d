// Constraint_ and OptimizedPoses_ conversions (conversions.h).

#include <string>

#include "cairn/dds/conversions.h"
#include "field_check.h"

namespace cairn::dds {

using internal::BorrowSequence;
using internal::FieldCheck;

namespace {

ConstraintKind KindFrom(const FieldCheck& check, std::uint8_t kind) {
  switch (kind) {
    case cairn_msg_dds__Constraint_Constants_KIND_ODOMETRY:
      return ConstraintKind::kOdometry;
    case cairn_msg_dds__Constraint_Constants_KIND_LOOP:
      return ConstraintKind::kLoop;
    case cairn_msg_dds__Constraint_Constants_KIND_PRIOR:
      return ConstraintKind::kPrior;
    default:
      check.Fail("kind", "unknown value " + std::to_string(kind) +
                             " (expected 0 odometry, 1 loop or 2 prior)");
  }
}

}  // namespace

Outgoing<msg::Constraint> ToIdl(const ConstraintRecord& record) {
  Outgoing<msg::Constraint> out;
  msg::Constraint& m = out.msg;
  m.header = internal::HeaderToIdl(record.stamp, kConstraintFrameId);
  m.producer_id = record.producer;
  m.from_robot_id = record.from.robot;
  m.from_keyframe_id = record.from.keyframe;
  m.to_robot_id = record.to.robot;
  m.to_keyframe_id = record.to.keyframe;
  m.kind = static_cast<std::uint8_t>(record.kind);
  m.pose_from_to = ToIdl(record.T_from_to);
  for (int i = 0; i < 36; ++i) m.information[i] = record.information(i / 6, i % 6);
  m.sequence_number = record.sequence;
  m.fallback = record.fallback;
  return out;
}

ConstraintRecord FromIdl(const msg::Constraint& m) {
  const FieldCheck check("Constraint_");
  ConstraintRecord r;
  r.stamp = check.HeaderFrom(m.header).stamp.ToSeconds();
  r.producer = m.producer_id;
  r.from = {m.from_robot_id, m.from_keyframe_id};
  r.to = {m.to_robot_id, m.to_keyframe_id};
  r.kind = KindFrom(check, m.kind);
  r.T_from_to = internal::UncheckedPoseFromIdl(m.pose_from_to);
  for (int i = 0; i < 36; ++i) r.information(i / 6, i % 6) = m.information[i];
  r.sequence = check.Sequence(m.sequence_number, "sequence_number");
  r.fallback = m.fallback;
  check.Check(Validate(r));
  r.T_from_to.rotation.normalize();
  r.information = 0.5 * (r.information + r.information.transpose());
  return r;
}

Outgoing<msg::OptimizedPoses, msg::KeyframePose> ToIdl(const OptimizedPosesRecord& record) {
  Outgoing<msg::OptimizedPoses, msg::KeyframePose> out;
  out.elements.reserve(record.poses.size());
  for (const KeyframePose& p : record.poses) {
    msg::KeyframePose e{};
    e.robot_id = p.key.robot;
    e.keyframe_id = p.key.keyframe;
    e.pose_world_keyframe = ToIdl(p.T_world_keyframe);
    out.elements.push_back(e);
  }
  out.msg.header = internal::HeaderToIdl(record.header);
  out.msg.graph_revision = record.graph_revision;
  out.msg.poses = BorrowSequence<dds_sequence_cairn_msg_dds__KeyframePose_>(out.elements);
  return out;
}

OptimizedPosesRecord FromIdl(const msg::OptimizedPoses& m) {
  const FieldCheck check("OptimizedPoses_");
  OptimizedPosesRecord r;
  r.header = check.HeaderFrom(m.header);
  r.graph_revision = m.graph_revision;
  const msg::KeyframePose* poses = check.Elements(m.poses, "poses");
  r.poses.reserve(m.poses._length);
  for (std::uint32_t i = 0; i < m.poses._length; ++i) {
    const std::string field = "poses[" + std::to_string(i) + "].pose_world_keyframe";
    r.poses.push_back(
        KeyframePose{{poses[i].robot_id, poses[i].keyframe_id},
                     PoseFromIdl(poses[i].pose_world_keyframe, check.message(), field)});
  }
  return r;
}

}  // namespace cairn::dds
