#include "cairn/evaluation/odometry_stats.h"

namespace cairn::evaluation {
namespace {

using nlohmann::json;

json StageTimesJson(const OdometryStageTimes& t, double frames) {
  const double n = frames > 0 ? frames : 1.0;
  return json{{"depth_time", t.depth_time / n},
              {"detect_intensity", t.detect_intensity / n},
              {"detect_depth", t.detect_depth / n},
              {"cluster", t.cluster / n},
              {"match", t.match / n},
              {"ransac", t.ransac / n},
              {"icp", t.icp / n},
              {"reprojection", t.reprojection / n},
              {"covisibility", t.covisibility / n},
              {"total", t.total / n},
              {"evaluation", t.evaluation / n}};
}

json RecallJson(const RecallCounts& c) {
  return json{{"in_overlap", c.in_overlap},
              {"matched_correctly", c.matched_correctly},
              {"matched_wrongly", c.matched_wrongly},
              {"recall", c.Recall()},
              {"precision", c.Precision()}};
}

}  // namespace

json FrameJson(std::size_t frame, const OdometryFrameResult& r) {
  const Pose3& T = r.T_world_camera;
  return {{"frame", frame},
          {"timestamp", r.timestamp},
          {"t_world_camera",
           {T.translation.x(), T.translation.y(), T.translation.z(), T.rotation.x(), T.rotation.y(),
            T.rotation.z(), T.rotation.w()}},
          {"registration", ToString(r.registration)},
          {"is_keyframe", r.is_keyframe},
          {"keyframe_id", r.keyframe_id},
          {"keypoint_matches", r.keypoint_matches},
          {"inliers", r.inliers},
          {"refined_by_icp", r.refined_by_icp},
          {"refined_by_reprojection", r.refined_by_reprojection},
          {"degenerate", r.degenerate},
          {"degenerate_direction", r.degenerate_direction},
          {"icp_degenerate", r.icp_degenerate},
          {"used_dsig", r.used_dsig},
          {"clusters", r.clustered ? json(r.clusters) : json(nullptr)},
          {"matched_clusters", r.clusters_matched ? json(r.matched_clusters) : json(nullptr)},
          {"fallback_reason", r.fallback_reason},
          {"covisibility", r.covisibility.ran ? json{{"candidates", r.covisibility.candidates},
                                                     {"accepted", r.covisibility.accepted},
                                                     {"failed", r.covisibility.failed},
                                                     {"disagreed", r.covisibility.disagreed}}
                                              : json(nullptr)},
          {"ms", StageTimesJson(r.times, 1.0)}};
}

void OdometryStats::Add(std::size_t frame, const OdometryFrameResult& r) {
  ++frames_;
  times_ += r.times;
  clusters_ += r.clusters;
  matched_clusters_ += r.matched_clusters;
  cluster_matching_frames_ += r.clusters_matched ? 1 : 0;
  clustered_frames_ += r.clustered ? 1 : 0;
  icp_degenerate_ += r.icp_degenerate ? 1 : 0;
  if (r.degenerate)
    degenerate_list_.push_back({{"frame", frame}, {"direction", r.degenerate_direction}});
  kept_ += r.clustering.keypoints_kept;
  dropped_ += r.clustering.keypoints_dropped;
  degenerate_ += r.degenerate ? 1 : 0;
  single_keypoint_frames_ += r.single_keypoints ? 1 : 0;
  dsig_frames_ += r.used_dsig ? 1 : 0;
  if (r.covisibility.ran) {
    covisibility_.ran = true;
    covisibility_.candidates += r.covisibility.candidates;
    covisibility_.accepted += r.covisibility.accepted;
    covisibility_.failed += r.covisibility.failed;
    covisibility_.disagreed += r.covisibility.disagreed;
  }
  if (!r.fallback_reason.empty()) {
    ++fallbacks_;
    fallback_list_.push_back({{"frame", frame},
                              {"registration", ToString(r.registration)},
                              {"reason", r.fallback_reason}});
  }
}

void OdometryStats::AddRecall(const FrameRecall& r) {
  if (r.cluster) cluster_recall_ += *r.cluster, has_recall_ = true;
  if (r.appearance_cluster)
    appearance_cluster_recall_ += *r.appearance_cluster, has_appearance_ = true;
  if (r.keypoint) keypoint_recall_ += *r.keypoint, has_recall_ = true;
}

json OdometryStats::Json(std::size_t keyframes, const std::string& mode,
                         const std::string& intrinsics, double seconds, bool use_clusters) const {
  const double n = frames_ > 0 ? static_cast<double>(frames_) : 1.0;
  json stats{{"frames", frames_},
             {"keyframes", keyframes},
             {"mode", mode},
             {"keypoints_kept", kept_},
             {"keypoints_dropped", dropped_},
             {"fallbacks", fallbacks_},
             {"degenerate", degenerate_},
             {"degenerate_frames", degenerate_list_},
             {"icp_degenerate", icp_degenerate_},
             {"single_keypoint_frames", single_keypoint_frames_},
             {"dsig_frames", dsig_frames_},
             {"fallback_frames", fallback_list_},
             {"ms_per_frame", 1000.0 * seconds / n},
             {"stage_ms_per_frame", StageTimesJson(times_, n)},
             {"intrinsics", intrinsics}};
  // Keys of a stage that did not run are left out: clusters per clustered frame,
  // matched clusters per frame whose association ran (it and its keyframe were clustered).
  if (clustered_frames_ > 0) {
    stats["clusters_per_frame"] =
        static_cast<double>(clusters_) / static_cast<double>(clustered_frames_);
    stats["clustered_frames"] = clustered_frames_;
  }
  // The covisibility step ran on some keyframe (not with a window of 1, `--chain`).
  if (covisibility_.ran)
    stats["covisibility"] = {{"candidates", covisibility_.candidates},
                             {"accepted", covisibility_.accepted},
                             {"failed", covisibility_.failed},
                             {"disagreed", covisibility_.disagreed}};
  if (cluster_matching_frames_ > 0) {
    stats["matched_clusters"] = matched_clusters_;
    stats["matched_clusters_per_frame"] =
        static_cast<double>(matched_clusters_) / static_cast<double>(cluster_matching_frames_);
    stats["cluster_matching_frames"] = cluster_matching_frames_;
  }
  if (has_recall_) {
    if (use_clusters) {
      stats["cluster_recall"] = cluster_recall_.Recall();
      stats["cluster_recall_counts"] = RecallJson(cluster_recall_);
      // The appearance-only matching (the seed's), before the guided pass replaced its association.
      if (has_appearance_)
        stats["appearance_cluster_recall_counts"] = RecallJson(appearance_cluster_recall_);
    }
    stats["keypoint_recall"] = keypoint_recall_.Recall();
    stats["keypoint_recall_counts"] = RecallJson(keypoint_recall_);
  }
  return stats;
}

}  // namespace cairn::evaluation
