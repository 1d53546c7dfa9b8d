#include "cairn/frontend/frame_detail_observer.h"

namespace cairn {

void FrameDetailObserver::OnFrame(const OdometryStep& step) {
  last_ = OdometryFrameDetail{};
  last_.features = step.current.features;
  last_.depth_features = step.current.depth_features;
  last_.clusters = step.current.clusters;
  last_.clustering = step.current.clustering;
  last_.reference_keyframe = step.keyframe_id;
  if (step.keyframe == nullptr || step.to_keyframe == nullptr) return;
  const RegistrationResult& registration = *step.to_keyframe;
  if (registration.matches.clusters) last_.cluster_matches = *registration.matches.clusters;
  if (registration.matches.cluster_inliers) {
    last_.inlier_matches = *registration.matches.cluster_inliers;
  } else if (registration.converged()) {
    const FeatureSet& reference = step.keyframe->features;
    const std::vector<KeypointMatch> matches = last_.cluster_matches.AllMatches();
    for (std::size_t i = 0; i < matches.size(); ++i) {
      const Keypoint& a = last_.features.keypoints[static_cast<std::size_t>(matches[i].a)];
      const Keypoint& b = reference.keypoints[static_cast<std::size_t>(matches[i].b)];
      if (a.has_depth && b.has_depth &&
          (registration.T_reference_current * a.point_camera - b.point_camera).norm() <=
              inlier_threshold_m_)
        last_.inlier_matches.push_back(static_cast<int>(i));
    }
  }
}

}  // namespace cairn
