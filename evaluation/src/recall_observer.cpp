#include "cairn/evaluation/recall_observer.h"

#include <utility>
#include <vector>

namespace cairn::evaluation {
RecallObserver::RecallObserver(const OdometryOptions& options)
    : matching_(options.matching), dsig_(options.mode == OdometryMode::kDsig) {}

void RecallObserver::Expect(FrameTruth truth) { expected_ = std::move(truth); }

bool RecallObserver::Evaluable(const FrameTruth& truth) const {
  return !dsig_ && truth.HasLabels() && truth.T_world_camera.has_value();
}

bool RecallObserver::WantsClusters() const { return Evaluable(expected_); }

void RecallObserver::OnFrame(const OdometryStep& step) {
  const FrameTruth truth = std::move(expected_);
  expected_ = FrameTruth{};
  last_ = FrameRecall{};
  if (step.to_keyframe != nullptr && step.keyframe != nullptr && keyframe_truth_ &&
      Evaluable(truth)) {
    const ProcessedFrame& current = step.current;
    const ProcessedFrame& reference = *step.keyframe;
    const Frame& frame_current = current.frame;
    const Frame& frame_reference = reference.frame;
    const FrameTruth& truth_reference = *keyframe_truth_;
    const RegistrationMatches& matches = step.to_keyframe->matches;
    if (matches.clusters)
      last_.cluster = EvaluateClusterRecall(
          frame_current, truth, current.features, current.clusters, frame_reference,
          truth_reference, reference.features, reference.clusters, *matches.clusters);
    if (matches.appearance_clusters)
      last_.appearance_cluster = EvaluateClusterRecall(
          frame_current, truth, current.features, current.clusters, frame_reference,
          truth_reference, reference.features, reference.clusters, *matches.appearance_clusters);
    // The single-keypoint baseline: the detector's budget, as the registration matches it (the
    // foreground's extra keypoints are for the clusters); matched here when the registration did
    // not.
    const std::vector<int> baseline_current = RegistrationKeypoints(current.features, false);
    std::vector<KeypointMatch> single;
    if (!matches.single)
      single = MatchKeypoints(current.features, baseline_current, reference.features,
                              RegistrationKeypoints(reference.features, false), matching_.ratio,
                              matching_.flann_checks);
    last_.keypoint = EvaluateKeypointRecall(
        frame_current, truth, current.features, frame_reference, truth_reference,
        reference.features, matches.single ? *matches.single : single, baseline_current);
    if (last_.cluster) totals_.cluster += *last_.cluster, totals_.has_cluster = true;
    if (last_.appearance_cluster)
      totals_.appearance_cluster += *last_.appearance_cluster,
          totals_.has_appearance_cluster = true;
    totals_.keypoint += *last_.keypoint, totals_.has_keypoint = true;
  }
  if (step.result.is_keyframe)
    keyframe_truth_ = Evaluable(truth) ? std::optional<FrameTruth>(truth) : std::nullopt;
}

}  // namespace cairn::evaluation
