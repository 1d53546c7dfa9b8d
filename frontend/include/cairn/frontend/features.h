#pragma once
// Keypoints and descriptors on the intensity image and on the depth image rendered as grey
// (seed 000 Sect. 3.2): one detector interface, SIFT by default, ORB and AKAZE as fast options.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cairn/frontend/frame.h"

namespace cairn {

enum class DetectorKind { kSift, kOrb, kAkaze };
const char* ToString(DetectorKind kind);  // "sift", "orb", "akaze"
std::optional<DetectorKind> DetectorKindFromString(const std::string& text);  // nullopt: unknown

/// One keypoint of a frame. `point_camera` is the back-projected 3D point in the camera frame
/// (metres), valid only when `has_depth` (the depth under the keypoint is valid).
struct Keypoint {
  Eigen::Vector2f pixel = Eigen::Vector2f::Zero();  // (u, v), OpenCV's pixel convention
  float size = 0.0F;                                // diameter of the meaningful neighbourhood, px
  float angle = -1.0F;                              // degrees, -1 = none
  float response = 0.0F;                            // detector strength, larger = stronger
  int octave = 0;                                   // pyramid octave, as cv::KeyPoint packs it
  bool has_depth = false;
  Eigen::Vector3d point_camera = Eigen::Vector3d::Zero();
  // Kept by the priority budget beyond the max_features (FeatureOptions::priority_features); they
  // follow the others in the set.
  bool priority = false;
};

/// The keypoints of one image with their descriptors, row k of `descriptors` for keypoint k:
/// CV_32F (SIFT, 128 columns) or CV_8U (ORB, AKAZE: binary, compared by Hamming distance).
struct FeatureSet {
  DetectorKind kind = DetectorKind::kSift;
  std::vector<Keypoint> keypoints;
  cv::Mat descriptors;

  std::size_t size() const { return keypoints.size(); }
  bool empty() const { return keypoints.empty(); }
  bool BinaryDescriptors() const { return descriptors.type() == CV_8U; }
};

struct FeatureOptions {
  DetectorKind detector = DetectorKind::kSift;
  int max_features = 1500;  // strongest kept, >= 0; 0 = all
  // SIFT and AKAZE with max_features > 0: the budget is spread over the image, a grid of
  // spread_cell_px square cells, instead of going to the strongest responses wherever they are:
  // each cell first keeps its strongest keypoints up to an equal share of max_features, the budget
  // the cells leave unused goes to the strongest of the rest. Pixels, >= 0; 0 = the strongest
  // max_features. Off by default: it trades cluster recall for precision and costs SIFT time
  // (docs/frontend_tuning_log.md).
  int spread_cell_px = 0;
  // SIFT and AKAZE with max_features > 0: up to this many keypoints more, the strongest of those
  // inside the priority mask passed to Detect that the max_features left out (the odometry passes
  // the depth foreground, where the landmark clusters form). They come after the others and are
  // marked (Keypoint::priority). >= 0; 0 = none.
  int priority_features = 0;
  // SIFT with priority_features: they are chosen among the strongest priority_candidates
  // detections (at least max_features), described in the same pass; 0 = among all detections,
  // described after the selection, at the cost of a second image pyramid.
  int priority_candidates = 0;
  // SIFT's contrast threshold (OpenCV's default 0.04 finds few keypoints on dim RGB-D images).
  double sift_contrast_threshold = 0.02;
  float orb_fast_threshold = 12.0F;  // ORB's FAST threshold, grey levels (0-255)
  // Detect on the image resized by this factor (keypoints are mapped back to full resolution).
  // In (0.05, 1]. OpenCV's SIFT doubles its input for the first octave; 0.5 skips that 4x larger
  // level.
  double detection_scale = 1.0;
};

/// Detects keypoints on a grey CV_8UC1 image inside `mask` (empty = everywhere) and attaches the 3D
/// point from `depth` (CV_32F metres, 0/NaN = none) where `valid` (empty = finite positive depth).
class FeatureDetector {
 public:
  explicit FeatureDetector(const FeatureOptions& options = {});
  ~FeatureDetector();
  FeatureDetector(FeatureDetector&&) noexcept;
  FeatureDetector& operator=(FeatureDetector&&) noexcept;

  const FeatureOptions& options() const { return options_; }
  /// Throws InputError when the images are empty, of the wrong type or of different sizes.
  /// `priority` (CV_8UC1, empty = none): where FeatureOptions::priority_features are kept.
  FeatureSet Detect(const cv::Mat& grey, const cv::Mat& mask, const cv::Mat& depth,
                    const cv::Mat& valid, const PinholeCamera& camera,
                    const cv::Mat& priority = cv::Mat()) const;

 private:
  FeatureOptions options_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The frame's intensity as CV_8UC1 (BGR converted to grey; grey images returned as they are).
cv::Mat IntensityImage(const Frame& frame);

/// The seed's depth grey image: valid depths in [min_depth_m, max_depth_m] mapped linearly to
/// 1..255 (near = dark), invalid and out-of-range pixels 0. With min >= max, the range of the
/// frame's valid depths.
cv::Mat DepthToGrey(const cv::Mat& depth, const cv::Mat& valid, float min_depth_m = 0.0F,
                    float max_depth_m = 0.0F);

}  // namespace cairn
