#pragma once
// Plain C++ records of Cairn's DDS messages (idl/cairn_msgs.idl) with Cairn's types (Pose3,
// Eigen matrices, ConstraintKind) in place of the IDL's. Keyframe_ and Constraint_ travel as
// graph/keyframe_records.h's KeyframeRecord and ConstraintRecord (the vocabulary the store and the
// service use); the others are declared here. conversions.h converts between them and the
// generated C structs, validating what arrives.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/graph/constraint.h"
#include "cairn/graph/keyframe_records.h"
#include "cairn/graph/pose.h"

namespace cairn::dds {

// builtin_interfaces/Time.
struct Stamp {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;  // < 1e9

  // Rounds to the nearest nanosecond. Precondition: finite, within the int32 seconds range.
  static Stamp FromSeconds(double seconds);
  double ToSeconds() const { return sec + 1e-9 * nanosec; }
  bool operator==(const Stamp& o) const { return sec == o.sec && nanosec == o.nanosec; }
};

// std_msgs/Header.
struct Header {
  Stamp stamp;
  std::string frame_id;
};

// RgbdFrame_: images row-major, no padding; encodings and depth_scale as in the IDL.
struct RgbdFrameRecord {
  Header header;
  RobotId robot = 0;
  SequenceNumber sequence = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::string colour_encoding = "rgb8";  // rgb8 | bgr8 | mono8
  std::string depth_encoding = "16UC1";  // 16UC1 | 32FC1
  std::vector<std::uint8_t> colour;
  std::vector<std::uint8_t> depth;
  double depth_scale = 5000.0;            // raw depth units per metre (16UC1); 1 for 32FC1
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels
};

// Header frame ids of the graph messages (their records carry only the stamp): keyframe poses and
// optimised poses are in the world ("map") frame of their robot; a constraint is frame-free.
inline constexpr const char* kWorldFrameId = "map";
inline constexpr const char* kConstraintFrameId = "";

// KeyframePose_.
struct KeyframePose {
  KeyframeKey key;
  Pose3 T_world_keyframe;
};

// OptimizedPoses_.
struct OptimizedPosesRecord {
  Header header;
  std::uint64_t graph_revision = 0;
  std::vector<KeyframePose> poses;
};

// NodeStatus_ health; the values of NodeStatus_Constants (diagnostic_msgs levels).
enum class Health : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };
const char* ToString(Health health);

// StreamSequence_: how far a node has handled one stream (graph_service.h's acknowledged).
struct StreamSequence {
  StreamKey stream;
  SequenceNumber sequence = 0;
};

// NodeStatus_.
struct NodeStatusRecord {
  Header header;
  std::string node_name;
  Health health = Health::kOk;
  std::uint64_t received = 0;
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t gaps = 0;
  std::vector<StreamSequence> acknowledged;
  std::string last_error;
};

}  // namespace cairn::dds
