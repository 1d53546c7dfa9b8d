#pragma once
// Conversions between Cairn's records (records.h) and the idlc-generated C messages
// (messages.h).
//
// To IDL (sending): ToIdl(record) returns an Outgoing<Msg> whose msg can be passed to
// Writer<Msg>::Write. It does not copy strings or image buffers: msg points into `record`, so
// `record` must outlive the write and stay unchanged until then (dds_write serialises
// synchronously). Sequences of structs are stored in Outgoing::elements. Precondition: the record
// is valid (what FromIdl checks); ToIdl does not validate.
//
// From IDL (receiving): FromIdl(msg) validates every field and returns the record, or throws
// SampleError naming the message and the field ("Constraint_.information: ..."). It never
// crashes on a malformed sample and never returns a partly checked record. Checks:
//  - every double finite (no NaN or infinity), stamps with nanosec < 1e9, sequence numbers and
//    sequences that fit Cairn's types;
//  - Keyframe_ and Constraint_: the record is valid (graph/record_validation.h's Validate; the
//    error names its field in the IDL's spelling); then quaternions are normalised exactly and
//    information symmetrised exactly;
//  - Constraint_: a known kind value;
//  - poses (OptimizedPoses_): graph/record_validation.h's ValidatePose, then normalised;
//  - RgbdFrame_: known encodings, width and height > 0, image sizes that match them, positive
//    depth_scale, fx and fy;
//  - NodeStatus_: a known health value.

#include <string>
#include <vector>

#include "cairn/dds/error.h"
#include "cairn/dds/messages.h"
#include "cairn/dds/records.h"
#include "cairn/graph/pose.h"

namespace cairn::dds {

// A message ready to write, with storage for its sequences of `Element` structs. Move-only
// (msg points into elements, whose buffer moves with it).
template <class Msg, class Element = char>
struct Outgoing {
  Msg msg{};
  std::vector<Element> elements;

  Outgoing() = default;
  Outgoing(Outgoing&&) noexcept = default;
  Outgoing& operator=(Outgoing&&) noexcept = default;
  Outgoing(const Outgoing&) = delete;
  Outgoing& operator=(const Outgoing&) = delete;
};

// ---- building blocks -----------------------------------------------------------------------
msg::Pose ToIdl(const Pose3& pose);
// `message` and `field` name the pose in errors, e.g. ("Constraint_", "pose_from_to").
Pose3 PoseFromIdl(const msg::Pose& pose, const char* message, const std::string& field);

// ---- messages ------------------------------------------------------------------------------
Outgoing<msg::RgbdFrame> ToIdl(const RgbdFrameRecord& record);
RgbdFrameRecord FromIdl(const msg::RgbdFrame& message);

Outgoing<msg::Keyframe, msg::LandmarkCluster> ToIdl(const KeyframeRecord& record);
KeyframeRecord FromIdl(const msg::Keyframe& message);

Outgoing<msg::Constraint> ToIdl(const ConstraintRecord& record);
ConstraintRecord FromIdl(const msg::Constraint& message);

Outgoing<msg::OptimizedPoses, msg::KeyframePose> ToIdl(const OptimizedPosesRecord& record);
OptimizedPosesRecord FromIdl(const msg::OptimizedPoses& message);

Outgoing<msg::NodeStatus, msg::StreamSequence> ToIdl(const NodeStatusRecord& record);
NodeStatusRecord FromIdl(const msg::NodeStatus& message);

}  // namespace cairn::dds
