#pragma once
// The covisibility window (ORB-SLAM's covisibility graph, RTAB-Map's local loop closures): a new
// keyframe is registered not only to its predecessor but to every recent keyframe whose estimated
// pose sees the same part of the scene, and every registration accepted becomes a constraint with
// its information. The backend's incremental optimiser then keeps the window consistent (the
// local mapper, local_mapping/): one bad registration between neighbours is outweighed by the
// other constraints of the window.
#include <string>
#include <vector>

#include "cairn/graph/constraint.h"

namespace cairn {

struct OdometryOptions;     // visual_odometry.h
struct OdometryStageTimes;  // visual_odometry.h
struct ProcessedFrame;      // processed_frame.h

struct CovisibilityOptions {
  // Recent keyframes kept as references (their frames and registration caches, ~4 MB each at
  // 640x480), the newest among them being the predecessor. 1: the chain of the earlier releases.
  int window_keyframes = 6;
  // A keyframe of the window is tried when the estimated motion from it is within these bounds
  // (metres; radians of the relative rotation): farther, the views hardly overlap.
  double max_distance_m = 1.0;
  double max_angle_rad = 0.6;
  // A registration becomes a constraint when RANSAC keeps at least this many inliers and it agrees
  // with the estimated motion within these bounds (a registration far from the estimate locked
  // onto a repeated structure; the odometry's own errors are a few centimetres).
  int min_inliers = 20;
  double max_disagreement_m = 0.15;
  double max_disagreement_rad = 0.15;
};

/// What the covisibility step did for one new keyframe.
struct CovisibilityReport {
  bool ran = false;    // the window holds keyframes besides the predecessor (never with a window
                       // of 1)
  int candidates = 0;  // keyframes of the window within the bounds (the predecessor not counted)
  int accepted = 0;    // registrations that became constraints
  int failed = 0;      // registrations that did not converge or kept too few inliers
  int disagreed = 0;   // converged, but too far from the estimated motion
};

/// One keyframe of the window: its id and its frame (pose and registration caches).
struct CovisibleKeyframe {
  int id = 0;
  ProcessedFrame* frame = nullptr;
};

/// Registers `keyframe` (id `keyframe_id`, pose estimated) to each keyframe of `window` within the
/// bounds of options.covisibility, by the keypoint registration (Register, without the dSig
/// fallback). Returns the accepted constraints (from = window keyframe, to = keyframe_id, kind
/// odometry); fills *report; adds the time spent to times->covisibility.
std::vector<Constraint3> RegisterToCovisibleKeyframes(const std::vector<CovisibleKeyframe>& window,
                                                      ProcessedFrame& keyframe, int keyframe_id,
                                                      const OdometryOptions& options,
                                                      CovisibilityReport* report,
                                                      OdometryStageTimes* times);

}  // namespace cairn
