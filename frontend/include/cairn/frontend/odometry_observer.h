#pragma once
// Observers of the odometry (visual_odometry.h): called once per processed frame, after the
// pipeline's steps, with what each step produced. Evaluation (recall against ground truth) and
// drawing detail attach one; the odometry runs none unless asked (VisualOdometry::AddObserver).
#include "cairn/frontend/frame_truth.h"
#include "cairn/frontend/processed_frame.h"
#include "cairn/frontend/registration.h"

namespace cairn {

struct OdometryFrameResult;  // visual_odometry.h

/// One frame's passage through the pipeline. The references are valid during the call only.
struct OdometryStep {
  const ProcessedFrame& current;  // its features, clusters (when clustered), pose
  const ProcessedFrame* keyframe =
      nullptr;           // the keyframe it was matched against (nullptr: first frame)
  int keyframe_id = -1;  // that keyframe's id (-1: none)
  const RegistrationResult* to_keyframe = nullptr;  // the registration to it (nullptr: first frame)
  const OdometryFrameResult& result;
};

class OdometryObserver {
 public:
  virtual ~OdometryObserver() = default;
  /// Asked before each frame's steps: true when this observer needs the frame's landmark clusters
  /// (the cluster step then runs on it; the registration does not change).
  virtual bool WantsClusters() const { return false; }
  /// After the frame's steps (not timed in OdometryStageTimes::total).
  virtual void OnFrame(const OdometryStep& step) = 0;
};

/// An observer that also takes each frame's ground truth, given beside the frame by whoever holds
/// it (a FrameSource's LastTruth) just before the odometry processes that frame. The odometry never
/// sees the truth; evaluation's observers (evaluation/recall_observer.h) implement this.
class TruthObserver : public OdometryObserver {
 public:
  /// The truth of the next frame the odometry processes (empty when the source has none).
  virtual void Expect(FrameTruth truth) = 0;
};

}  // namespace cairn
