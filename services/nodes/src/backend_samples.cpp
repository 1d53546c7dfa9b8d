#include "backend_samples.h"

#include <cstdint>
#include <limits>

#include "cairn/dds/conversions.h"
#include "cairn/dds/error.h"

namespace cairn::nodes::internal {
namespace {

SequenceNumber SequenceOf(std::uint64_t number) {
  return number > static_cast<std::uint64_t>(std::numeric_limits<SequenceNumber>::max())
             ? 0
             : static_cast<SequenceNumber>(number);
}

}  // namespace

Intake<KeyframeRecord> TakeIn(const dds::msg::Keyframe& message) {
  Intake<KeyframeRecord> intake;
  try {
    intake.record = dds::FromIdl(message);
  } catch (const dds::SampleError& e) {
    intake.malformed = true;
    intake.problem = "keyframe (robot " + std::to_string(message.robot_id) + ", sequence " +
                     std::to_string(message.sequence_number) + "): " + e.what();
    intake.stream = {StreamKind::kKeyframes, message.robot_id};
    intake.sequence = SequenceOf(message.sequence_number);
  }
  return intake;
}

Intake<ConstraintRecord> TakeIn(const dds::msg::Constraint& message) {
  Intake<ConstraintRecord> intake;
  try {
    intake.record = dds::FromIdl(message);
  } catch (const dds::SampleError& e) {
    intake.malformed = true;
    intake.problem = "constraint (producer " + std::to_string(message.producer_id) + ", sequence " +
                     std::to_string(message.sequence_number) + "): " + e.what();
    intake.stream = {StreamKind::kConstraints, message.producer_id};
    intake.sequence = SequenceOf(message.sequence_number);
  }
  return intake;
}

}  // namespace cairn::nodes::internal
