#pragma once
// The frontend node: runs the visual odometry (frontend/visual_odometry.h) on frames from a
// FrameSource (dataset folder, synthetic scene) or from rt/cairn/rgbd, and publishes every new
// keyframe on rt/cairn/keyframes and its odometry constraint to the previous keyframe on
// rt/cairn/constraints, with this robot's sequence numbers (graph/keyframe_records.h). It reads
// rt/cairn/status to know what the backend has acknowledged.
//
// Memory: the odometry's keyframes live in its KeyframeStore, bounded by odometry.keyframe_store
// (default: the images of the last 8 keyframes, 256 MiB in all; older keyframes keep their pose,
// constraint and clusters). It also keeps, for the run's outputs, every frame's pose relative to
// its keyframe, so that the per-frame trajectory can be rebuilt on the backend's optimised
// keyframe poses (FrameTrajectoryOn), and each keyframe's sampled, coloured depth for the map
// (keyframe_map.h).
//
// Publishing: keyframe k goes out before its constraint (from the previous keyframe to k); the
// first keyframe has none. Sequence numbers count from 1 per stream (the keyframes of this robot,
// the constraints this robot produces). Keyframes and constraints are transient-local and keep-all
// on the wire, so they reach a backend that starts (or restarts) later; before the first keyframe
// the node still waits (up to wait_for_backend) for a keyframe reader, so a run's timing starts
// with the backend there.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cairn/frontend/frame.h"
#include "cairn/frontend/odometry_observer.h"
#include "cairn/frontend/visual_odometry.h"
#include "cairn/graph/keyframe_records.h"  // OptimizedPoses
#include "cairn/graph/keyframe_records.h"
#include "cairn/graph/trajectory.h"
#include "cairn/nodes/keyframe_map.h"
#include "cairn/nodes/node_config.h"

namespace cairn::nodes {

struct FrontendNodeOptions {
  NodeConfig node;
  std::string name = "frontend";
  OdometryOptions odometry;
  // Keep each keyframe's sampled depth for the map (KeyframeClouds()).
  bool keep_keyframe_clouds = true;
  MapOptions map;
  // Before publishing the first keyframe: how long to wait for a reader of rt/cairn/keyframes
  // (keyframes published with no reader matched are lost; 0 = do not wait).
  std::chrono::milliseconds wait_for_backend{10000};
  // Run(): a progress line on standard error when it is a terminal.
  bool progress = true;
};

// One processed frame, for the run's outputs.
struct FrontendFrameRecord {
  double timestamp = 0;
  VertexId keyframe = 0;    // the keyframe it was registered to (or is)
  Pose3 T_keyframe_camera;  // its pose in that keyframe's frame
  Pose3 T_world_camera;     // the frontend's own estimate
  std::optional<Pose3> T_world_camera_truth;
};

// The options of the configuration file `file` (node_config.h): the top-level keys into `node`
// (ReadNodeConfig), and the "frontend" section, every key optional:
//   { "name": "frontend", "mode": "sift" | "orb" | "dsig", "detection_scale": 0.5,
//     "icp_stride": 4, "keep_keyframe_clouds": true, "wait_for_backend_ms": 10000,
//     "progress": true,
//     "map": { "pixel_stride": 4, "min_depth": 0.2, "max_depth": 3.5, "voxel_size": 0.015 } }
// Throws InputError naming the file and the key for an unknown key or a bad value.
FrontendNodeOptions ReadFrontendNodeOptions(const std::filesystem::path& file);

class FrontendNode {
 public:
  explicit FrontendNode(const FrontendNodeOptions& options);
  ~FrontendNode();
  FrontendNode(const FrontendNode&) = delete;
  FrontendNode& operator=(const FrontendNode&) = delete;

  // Processes one frame; publishes a keyframe and its constraint when the frame becomes one.
  // `truth` (optional): the frame's ground truth, kept in its record and given to the truth
  // observer (ObserveWithTruth) beside the frame; the odometry never sees it.
  OdometryFrameResult Process(const Frame& frame, const FrameTruth* truth = nullptr);
  // Called after each processed frame with its index (0-based) and result.
  using FrameObserver = std::function<void(std::size_t, const OdometryFrameResult&)>;

  // Processes every frame of `source` (at most max_frames, 0 = all) until its end or `stop`;
  // shows progress on a terminal (options.progress). Returns the frames processed.
  std::size_t Run(FrameSource& source, const std::atomic<bool>& stop,
                  const FrameObserver& observer = {}, std::size_t max_frames = 0);
  // Attaches an evaluation observer (evaluation::RecallObserver, say): it gets the ground truth
  // Run()'s source gives beside each frame, before the frame, and observes the odometry (not
  // owned; it must outlive the node's Run calls; nullptr detaches it). Off unless called.
  void ObserveWithTruth(TruthObserver* observer);
  // Subscribes to rt/cairn/rgbd and processes this robot's frames (others are ignored) until
  // `stop` (checked every 100 ms). A malformed sample is counted and skipped. Returns the frames
  // processed.
  std::size_t RunOnTopic(const std::atomic<bool>& stop, const FrameObserver& observer = {});
  // Waits until the backend's status acknowledges everything published (both streams); false on
  // timeout.
  bool WaitForAcknowledgement(std::chrono::milliseconds timeout);

  const std::vector<FrontendFrameRecord>& Frames() const;
  const std::vector<KeyframeCloud>& KeyframeClouds() const;
  // rt/cairn/rgbd samples that failed conversion (RunOnTopic).
  std::size_t RejectedFrameSamples() const;
  const VisualOdometry& odometry() const;
  SequenceNumber LastKeyframeSequence() const;
  SequenceNumber LastConstraintSequence() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The per-frame trajectory on optimised keyframe poses: T_world_camera = T_world_keyframe (from
// `poses`, for this robot) * T_keyframe_camera; frames whose keyframe has no optimised pose keep
// the frontend's estimate corrected by the nearest earlier keyframe's correction.
Trajectory FrameTrajectoryOn(const std::vector<FrontendFrameRecord>& frames, RobotId robot,
                             const OptimizedPoses& poses);

}  // namespace cairn::nodes
