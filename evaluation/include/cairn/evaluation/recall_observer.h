#pragma once
// Recall of the odometry's matching against ground truth (landmark_recall.h, seed 000's measure),
// as an observer of the odometry (odometry_observer.h): for each frame registered to a keyframe,
// the recall of the cluster association (the guided one, and the appearance-only one before it)
// and of single-keypoint matching, against that keyframe. The truth comes from the caller, beside
// each frame (Expect before VisualOdometry::Process); frames without object ids and a true pose,
// and mode dsig, are not evaluated.
#include <optional>

#include "cairn/evaluation/landmark_recall.h"
#include "cairn/frontend/frame_truth.h"
#include "cairn/frontend/odometry_observer.h"
#include "cairn/frontend/visual_odometry.h"

namespace cairn::evaluation {

struct FrameRecall {
  std::optional<RecallCounts> cluster;  // the association the odometry kept
  std::optional<RecallCounts>
      appearance_cluster;  // the appearance-only one, when the guided pass replaced it
  std::optional<RecallCounts> keypoint;  // single keypoints (the seed's baseline)
};

struct RecallTotals {
  RecallCounts cluster, appearance_cluster, keypoint;
  bool has_cluster = false, has_appearance_cluster = false, has_keypoint = false;
};

class RecallObserver : public TruthObserver {
 public:
  /// `options`: the odometry's (its mode and its matching options for the keypoint baseline).
  explicit RecallObserver(const OdometryOptions& options);

  /// The truth of the next frame the odometry processes (consumed by it).
  void Expect(FrameTruth truth) override;
  bool WantsClusters() const override;
  void OnFrame(const OdometryStep& step) override;

  const FrameRecall& Last() const { return last_; }  // of the last frame (all empty: not evaluated)
  const RecallTotals& Totals() const { return totals_; }

 private:
  bool Evaluable(const FrameTruth& truth) const;

  ClusterMatchOptions matching_;
  bool dsig_;
  FrameTruth expected_;
  std::optional<FrameTruth> keyframe_truth_;  // of the current keyframe, when evaluable
  FrameRecall last_;
  RecallTotals totals_;
};

}  // namespace cairn::evaluation
