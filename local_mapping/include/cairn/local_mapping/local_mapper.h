#pragma once
// The odometry with its keyframe graph kept consistent: every frame goes through VisualOdometry;
// when one becomes a keyframe, its constraints (from its predecessor and from the covisibility
// window, covisibility.h) enter the backend's incremental optimiser, the window around it is
// re-optimised (UpdateMode::kLocal), and the odometry follows the optimised keyframes
// (VisualOdometry::SetKeyframePoses). Finish() solves the whole graph once; FinalTrajectory()
// then puts every frame on its optimised keyframe.

#include <cstddef>
#include <vector>

#include "cairn/backend/incremental_optimizer.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/visual_odometry.h"
#include "cairn/graph/pose.h"
#include "cairn/graph/pose_graph.h"
#include "cairn/graph/trajectory.h"

namespace cairn {

struct LocalMapperOptions {
  // The window re-optimised after each keyframe: the keyframes within local_hops constraint hops
  // of the new one, at most local_max_vertices of them (the rest of their constraints held).
  IncrementalOptions optimizer = [] {
    IncrementalOptions o;
    o.local_hops = 2;
    o.local_max_vertices = 24;
    o.local_max_iterations = 10;
    return o;
  }();
  // After each update, the newest keyframes whose optimised poses go back to the odometry
  // (at least the optimiser's window).
  std::size_t keyframes_followed = 24;
};

/// What the local mapper did over a run.
struct LocalMapperReport {
  std::size_t updates = 0;           // window re-optimisations (one per keyframe but the first)
  std::size_t unusable_updates = 0;  // updates whose solve was not usable (poses kept)
  std::size_t covisibility_constraints = 0;  // constraints beside the chain
  double seconds = 0;                        // time in the optimiser, seconds
};

class LocalMapper {
 public:
  /// `odometry` is not owned and must outlive the mapper; it should be fresh (no frame yet).
  explicit LocalMapper(VisualOdometry& odometry, const LocalMapperOptions& options = {});

  /// Processes the next frame (VisualOdometry::Process); on a keyframe, optimises the window. The
  /// result's T_world_camera is the frame's pose on the keyframes as optimised so far.
  OdometryFrameResult Process(const Frame& frame);

  /// Solves the whole keyframe graph (UpdateMode::kFull) and moves the odometry's keyframes to it.
  UpdateSummary Finish();

  /// Every frame processed, T_world_camera = (its keyframe, as optimised now) * (the frame's
  /// pose in that keyframe as registered), at the frame's timestamp.
  Trajectory FinalTrajectory() const;
  /// The keyframe graph at the current estimates (first keyframe fixed).
  PoseGraph3 Graph() const;
  const LocalMapperReport& report() const { return report_; }

 private:
  struct FrameOnKeyframe {
    double timestamp = 0;
    int keyframe_id = 0;
    Pose3 T_keyframe_camera;
  };

  void AddKeyframeConstraints(const OdometryKeyframe& keyframe);
  void FollowOptimizedKeyframes(std::size_t newest);

  VisualOdometry& odometry_;
  LocalMapperOptions options_;
  IncrementalOptimizer3 optimizer_;
  std::vector<FrameOnKeyframe> frames_;
  LocalMapperReport report_;
};

}  // namespace cairn
