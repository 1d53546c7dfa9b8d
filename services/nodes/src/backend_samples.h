#pragma once
// How the backend node turns received messages into records for the service core.

#include <string>

#include "cairn/dds/messages.h"
#include "cairn/graph/keyframe_records.h"

namespace cairn::nodes::internal {

// A received message as a record, or, when conversion failed, its stream and sequence number and
// what is wrong (for GraphService::Reject).
template <class Record>
struct Intake {
  Record record;
  bool malformed = false;
  StreamKey stream;             // of a malformed message
  SequenceNumber sequence = 0;  // of a malformed message; 0 when beyond the int64 range
  std::string problem;          // for a malformed message: where it names itself and what is wrong
};

// FromIdl(message), or for a message that fails it (SampleError) the malformed intake.
Intake<KeyframeRecord> TakeIn(const dds::msg::Keyframe& message);
Intake<ConstraintRecord> TakeIn(const dds::msg::Constraint& message);

}  // namespace cairn::nodes::internal
