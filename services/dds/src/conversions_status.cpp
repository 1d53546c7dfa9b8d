// NodeStatus_ conversions (conversions.h).

#include <string>

#include "cairn/dds/conversions.h"
#include "field_check.h"

namespace cairn::dds {

using internal::Borrow;
using internal::FieldCheck;

Outgoing<msg::NodeStatus, msg::StreamSequence> ToIdl(const NodeStatusRecord& record) {
  Outgoing<msg::NodeStatus, msg::StreamSequence> out;
  out.elements.reserve(record.acknowledged.size());
  for (const StreamSequence& a : record.acknowledged) {
    out.elements.push_back(msg::StreamSequence{static_cast<std::uint8_t>(a.stream.kind),
                                               a.stream.producer,
                                               static_cast<std::uint64_t>(a.sequence)});
  }
  msg::NodeStatus& m = out.msg;
  m.header = internal::HeaderToIdl(record.header);
  m.node_name = Borrow(record.node_name);
  m.health = static_cast<std::uint8_t>(record.health);
  m.received = record.received;
  m.accepted = record.accepted;
  m.rejected = record.rejected;
  m.duplicates = record.duplicates;
  m.gaps = record.gaps;
  m.acknowledged =
      internal::BorrowSequence<dds_sequence_cairn_msg_dds__StreamSequence_>(out.elements);
  m.last_error = Borrow(record.last_error);
  return out;
}

NodeStatusRecord FromIdl(const msg::NodeStatus& m) {
  const FieldCheck check("NodeStatus_");
  NodeStatusRecord r;
  r.header = check.HeaderFrom(m.header);
  r.node_name = internal::String(m.node_name);
  if (m.health > cairn_msg_dds__NodeStatus_Constants_HEALTH_STALE)
    check.Fail("health", "unknown value " + std::to_string(m.health) +
                             " (expected 0 ok, 1 warn, 2 error or 3 stale)");
  r.health = static_cast<Health>(m.health);
  r.received = m.received;
  r.accepted = m.accepted;
  r.rejected = m.rejected;
  r.duplicates = m.duplicates;
  r.gaps = m.gaps;
  const msg::StreamSequence* acknowledged = check.Elements(m.acknowledged, "acknowledged");
  for (std::uint32_t i = 0; i < m.acknowledged._length; ++i) {
    const std::string field = "acknowledged[" + std::to_string(i) + "]";
    const msg::StreamSequence& a = acknowledged[i];
    if (a.stream > cairn_msg_dds__StreamSequence_Constants_STREAM_CONSTRAINTS)
      check.Fail(field + ".stream", "unknown value " + std::to_string(a.stream) +
                                        " (expected 0 keyframes or 1 constraints)");
    r.acknowledged.push_back(
        StreamSequence{StreamKey{static_cast<StreamKind>(a.stream), a.producer_id},
                       check.Sequence(a.sequence_number, field + ".sequence_number")});
  }
  r.last_error = internal::String(m.last_error);
  return r;
}

}  // namespace cairn::dds
