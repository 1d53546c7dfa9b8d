#pragma once
// The frontend statistics of a run, as `cairn odometry --stats-json` writes them and `cairn
// report` reads them (docs/run_folder.md, stats.json), gathered frame by frame. Shared by
// `cairn odometry` and `cairn run` / `cairn demo`.

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cairn/evaluation/recall_observer.h"
#include "cairn/frontend/visual_odometry.h"

namespace cairn::evaluation {

// One frame's result as a JSON object (the lines of `cairn odometry --frames-json`): index,
// timestamps, pose, registration, keyframe, matches, inliers, flags, the fallback's reason and the
// stage times (ms).
nlohmann::json FrameJson(std::size_t frame, const OdometryFrameResult& result);

class OdometryStats {
 public:
  // Counts one processed frame (`frame`: its 0-based index in the run).
  void Add(std::size_t frame, const OdometryFrameResult& result);
  // Counts one frame's recall (RecallObserver::Last()), when the run evaluates it.
  void AddRecall(const FrameRecall& recall);

  std::size_t frames() const { return frames_; }
  long fallbacks() const { return fallbacks_; }
  const OdometryStageTimes& times() const { return times_; }

  // stats.json. `seconds`: the frontend's wall time without the recall evaluation;
  // `use_clusters` as in OdometryOptions (cluster recall is reported only with clusters).
  nlohmann::json Json(std::size_t keyframes, const std::string& mode, const std::string& intrinsics,
                      double seconds, bool use_clusters) const;

 private:
  std::size_t frames_ = 0;
  OdometryStageTimes times_;
  long clusters_ = 0, matched_clusters_ = 0, kept_ = 0, dropped_ = 0, fallbacks_ = 0,
       degenerate_ = 0, single_keypoint_frames_ = 0, dsig_frames_ = 0;
  long cluster_matching_frames_ = 0, clustered_frames_ = 0, icp_degenerate_ = 0;
  nlohmann::json fallback_list_ = nlohmann::json::array();
  nlohmann::json degenerate_list_ = nlohmann::json::array();
  CovisibilityReport covisibility_;  // summed over the keyframes
  RecallCounts cluster_recall_, keypoint_recall_, appearance_cluster_recall_;
  bool has_recall_ = false, has_appearance_ = false;
};

}  // namespace cairn::evaluation
