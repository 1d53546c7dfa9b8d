#pragma once
// What the frontend announces and the backend service stores and optimises: keyframes and the
// constraints between them, as records of streams with sequence numbers. One vocabulary for the
// frontend node, the DDS messages (services/dds converts them to and from the IDL), the durable
// store (store/graph_store.h) and the service core (store/graph_service.h). What a valid record
// is: record_validation.h.
//
// Streams: every record belongs to a stream, the keyframes of one robot or the constraints of one
// producer (a robot's frontend, a loop-closure node), and carries that stream's sequence number,
// counted from 1 without gaps by the producer. Receivers use them to ignore duplicates and to
// report gaps (StreamKey).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "cairn/graph/constraint.h"
#include "cairn/graph/pose.h"

namespace cairn {

using SequenceNumber = std::int64_t;

// One keyframe of one robot. Keyframe ids are unique per robot.
struct KeyframeKey {
  RobotId robot = 0;
  VertexId keyframe = 0;
  bool operator<(const KeyframeKey& o) const {
    return robot != o.robot ? robot < o.robot : keyframe < o.keyframe;
  }
  bool operator==(const KeyframeKey& o) const { return robot == o.robot && keyframe == o.keyframe; }
  bool operator!=(const KeyframeKey& o) const { return !(*this == o); }
};

// A landmark cluster of a keyframe, summarised (frontend/landmark_cluster.h has the full one), in
// the keyframe's camera frame.
struct ClusterSummary {
  std::uint32_t id = 0;                                // unique within the keyframe
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // metres
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();    // axis-aligned size, metres, >= 0
  std::uint32_t keypoint_count = 0;
};

// A keyframe as its robot's frontend announced it. Its stream: the keyframes of `robot`.
struct KeyframeRecord {
  RobotId robot = 0;
  VertexId keyframe = 0;
  SequenceNumber sequence = 0;
  double stamp = 0.0;      // capture time, seconds (the sensor's epoch)
  Pose3 T_world_keyframe;  // the frontend's estimate, in the robot's world frame
  std::vector<ClusterSummary> clusters;

  KeyframeKey key() const { return {robot, keyframe}; }
};

// A relative-pose measurement between two keyframes (possibly of two robots): the pose of `to`
// in the frame of `from`. Its stream: the constraints of `producer`.
struct ConstraintRecord {
  using Information = Eigen::Matrix<double, 6, 6>;

  KeyframeKey from;
  KeyframeKey to;
  ConstraintKind kind = ConstraintKind::kOdometry;
  Pose3 T_from_to;
  // Inverse covariance in pose.h's tangent order [translation (x, y, z), rotation (rx, ry, rz)];
  // symmetric positive semi-definite.
  Information information = Information::Identity();
  RobotId producer = 0;  // the robot (node) whose stream `sequence` counts
  SequenceNumber sequence = 0;
  double stamp = 0.0;     // when the measurement was made (the `to` keyframe's capture), seconds
  bool fallback = false;  // a fallback or degenerate registration produced it (weak information)
};

// The pose of one keyframe after an optimisation.
struct OptimizedPose {
  RobotId robot = 0;
  VertexId keyframe = 0;
  Pose3 T_world_keyframe;
  std::int64_t revision = 0;  // the graph revision that computed this pose
};

// The optimised poses of every keyframe of a graph revision.
struct OptimizedPoses {
  std::int64_t revision = 0;         // the graph revision; 0: none yet
  std::vector<OptimizedPose> poses;  // ordered by (robot, keyframe)
};

enum class StreamKind : std::uint8_t { kKeyframes = 0, kConstraints = 1 };
const char* ToString(StreamKind kind);

// One producer's stream of records.
struct StreamKey {
  StreamKind kind = StreamKind::kKeyframes;
  RobotId producer = 0;
  bool operator<(const StreamKey& o) const {
    return kind != o.kind ? kind < o.kind : producer < o.producer;
  }
  bool operator==(const StreamKey& o) const { return kind == o.kind && producer == o.producer; }
};

inline StreamKey StreamOf(const KeyframeRecord& k) { return {StreamKind::kKeyframes, k.robot}; }
inline StreamKey StreamOf(const ConstraintRecord& c) {
  return {StreamKind::kConstraints, c.producer};
}

}  // namespace cairn
