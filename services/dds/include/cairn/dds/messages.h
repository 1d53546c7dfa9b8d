#pragma once
// The idlc-generated C message types (idl/cairn_msgs.idl) under short C++ names, and the traits
// that tie each type to its descriptor, topic name and QoS profile.

#include <dds/dds.h>

#include "cairn/dds/qos.h"
#include "cairn/dds/topics.h"
#include "cairn_msgs.h"  // generated into the build tree by idlc (target cairn::idl)

namespace cairn::dds {

namespace msg {
using Time = builtin_interfaces_msg_dds__Time_;
using Header = std_msgs_msg_dds__Header_;
using Point = geometry_msgs_msg_dds__Point_;
using Vector3 = geometry_msgs_msg_dds__Vector3_;
using Quaternion = geometry_msgs_msg_dds__Quaternion_;
using Pose = geometry_msgs_msg_dds__Pose_;
using RgbdFrame = cairn_msg_dds__RgbdFrame_;
using LandmarkCluster = cairn_msg_dds__LandmarkCluster_;
using Keyframe = cairn_msg_dds__Keyframe_;
using Constraint = cairn_msg_dds__Constraint_;
using KeyframePose = cairn_msg_dds__KeyframePose_;
using OptimizedPoses = cairn_msg_dds__OptimizedPoses_;
using StreamSequence = cairn_msg_dds__StreamSequence_;
using NodeStatus = cairn_msg_dds__NodeStatus_;
}  // namespace msg

// MessageTraits<Msg>: descriptor (the idlc topic descriptor), kTopic (the default topic name)
// and Qos() (the topic's QoS profile, qos.h). Defined for the five top-level messages.
template <class Msg>
struct MessageTraits;

template <>
struct MessageTraits<msg::RgbdFrame> {
  static const dds_topic_descriptor_t* descriptor() { return &cairn_msg_dds__RgbdFrame__desc; }
  static constexpr const char* kTopic = topics::kRgbd;
  static dds::Qos Qos() { return RgbdQos(); }
};

template <>
struct MessageTraits<msg::Keyframe> {
  static const dds_topic_descriptor_t* descriptor() { return &cairn_msg_dds__Keyframe__desc; }
  static constexpr const char* kTopic = topics::kKeyframes;
  static dds::Qos Qos() { return KeyframesQos(); }
};

template <>
struct MessageTraits<msg::Constraint> {
  static const dds_topic_descriptor_t* descriptor() { return &cairn_msg_dds__Constraint__desc; }
  static constexpr const char* kTopic = topics::kConstraints;
  static dds::Qos Qos() { return ConstraintsQos(); }
};

template <>
struct MessageTraits<msg::OptimizedPoses> {
  static const dds_topic_descriptor_t* descriptor() { return &cairn_msg_dds__OptimizedPoses__desc; }
  static constexpr const char* kTopic = topics::kOptimizedPoses;
  static dds::Qos Qos() { return OptimizedPosesQos(); }
};

template <>
struct MessageTraits<msg::NodeStatus> {
  static const dds_topic_descriptor_t* descriptor() { return &cairn_msg_dds__NodeStatus__desc; }
  static constexpr const char* kTopic = topics::kStatus;
  static dds::Qos Qos() { return StatusQos(); }
};

}  // namespace cairn::dds
