#pragma once
// The odometry's first steps on a frame (seed 000 Sect. 3.2): intensity keypoints, then, where
// they are needed, depth keypoints and landmark clusters. Internal.
#include <optional>

#include "cairn/frontend/features.h"
#include "cairn/frontend/processed_frame.h"
#include "cairn/frontend/visual_odometry.h"

namespace cairn::internal {

class FrameExtractor {
 public:
  explicit FrameExtractor(const OdometryOptions& options);

  /// The frame's value with its intensity keypoints (none in mode dsig); with use_clusters off,
  /// the keypoint counts in clustering.
  /// T_colour_depth: the depth capture's pose in the colour capture's camera frame, when the depth
  /// is to be moved to the colour image's instant first (MoveDepthToColourTime).
  ProcessedFrame DetectKeypoints(const Frame& frame, const std::optional<Pose3>& T_colour_depth,
                                 OdometryStageTimes* times);
  /// Depth keypoints on the foreground's depth grey image and the landmark clusters; once per
  /// frame (nothing when already clustered, with use_clusters off or in mode dsig).
  void ExtractClusters(ProcessedFrame& frame, OdometryStageTimes* times) const;

 private:
  const cv::Mat& Foreground(ProcessedFrame& frame) const;

  const OdometryOptions& options_;
  std::optional<PinholeCamera> prepared_camera_;  // the last frames' camera with its pixel rays
  FeatureDetector detector_;
  FeatureDetector
      depth_detector_;  // on the depth grey image: low contrast, no cap (little texture)
};

}  // namespace cairn::internal
