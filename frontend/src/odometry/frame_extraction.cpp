#include "frame_extraction.h"

#include "cairn/frontend/depth_time_compensation.h"
#include "stage_clock.h"

namespace cairn::internal {
namespace {

FeatureOptions DepthDetectorOptions(const OdometryOptions& o) {
  FeatureOptions f = o.IntensityFeatureOptions();
  f.sift_contrast_threshold = o.depth_sift_contrast_threshold;
  f.max_features = 0;
  f.detection_scale = 1.0;  // the depth silhouettes are thin: full resolution
  return f;
}

}  // namespace

FrameExtractor::FrameExtractor(const OdometryOptions& options)
    : options_(options),
      detector_(options.IntensityFeatureOptions()),
      depth_detector_(DepthDetectorOptions(options)) {}

// The frame's depth foreground (background subtraction, seed 000 Sect. 3.2.1 step 1), computed
// once for the priority keypoints, the depth keypoints and the clusters.
const cv::Mat& FrameExtractor::Foreground(ProcessedFrame& d) const {
  if (d.foreground.empty()) d.foreground = DepthForegroundMask(d.frame, options_.clusters);
  return d.foreground;
}

ProcessedFrame FrameExtractor::DetectKeypoints(const Frame& frame,
                                               const std::optional<Pose3>& T_colour_depth,
                                               OdometryStageTimes* times) {
  ProcessedFrame data;
  // What the later steps read (headers only; the sensor's raw fringe and amplitude images are not
  // kept alive).
  data.frame.timestamp = frame.timestamp;
  data.frame.image = frame.image;
  data.frame.depth = frame.depth;
  data.frame.valid = frame.valid;
  // The camera with its pixel rays, built once per calibration (distorted cameras only).
  if (!prepared_camera_ || !prepared_camera_->SameCalibration(frame.camera))
    prepared_camera_ = frame.camera.WithPixelRays();
  data.frame.camera = *prepared_camera_;
  data.frame.source = frame.source;
  if (T_colour_depth) {  // the moved depth holds the trusted pixels only: no mask needed
    const auto moving = StageClock::now();
    data.frame.depth =
        MoveDepthToColourTime(frame.depth, frame.valid, data.frame.camera, *T_colour_depth);
    data.frame.valid = cv::Mat();
    times->depth_time += MillisecondsSince(moving);
  }
  data.valid = data.frame.ValidMask();
  if (options_.mode == OdometryMode::kDsig) return data;
  const auto start = StageClock::now();
  // The extra keypoint budget goes to the depth foreground, where the landmark clusters form.
  const bool prioritised = options_.use_clusters && options_.features.priority_features > 0 &&
                           options_.features.max_features > 0 &&
                           detector_.options().detector != DetectorKind::kOrb;
  const cv::Mat priority = prioritised ? Foreground(data) : cv::Mat();
  data.features = detector_.Detect(IntensityImage(frame), cv::Mat(), data.frame.depth, data.valid,
                                   data.frame.camera, priority);
  times->detect_intensity = MillisecondsSince(start);
  if (!options_.use_clusters)
    for (const Keypoint& k : data.features.keypoints)
      (k.has_depth ? data.clustering.keypoints_kept : data.clustering.keypoints_dropped)++;
  return data;
}

void FrameExtractor::ExtractClusters(ProcessedFrame& d, OdometryStageTimes* times) const {
  if (d.clustered || !options_.use_clusters || options_.mode == OdometryMode::kDsig) return;
  auto start = StageClock::now();
  // The seed's depth keypoints: on the foreground's depth grey image (background subtracted).
  const cv::Mat depth_grey = ForegroundDepthGrey(d.frame, Foreground(d));
  d.depth_features =
      depth_detector_.Detect(depth_grey, cv::Mat(), d.frame.depth, d.valid, d.frame.camera);
  times->detect_depth += MillisecondsSince(start);
  start = StageClock::now();
  d.clusters = ClusterLandmarks(d.frame, d.depth_features, d.features, options_.clusters,
                                &d.clustering, Foreground(d));
  times->cluster += MillisecondsSince(start);
  d.clustered = true;
}

}  // namespace cairn::internal
