#pragma once
// Keyframes as values other modules hold (loop closure, the map, the backend's records), and the
// store that keeps them within a stated memory bound.
#include <cstddef>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "cairn/frontend/camera.h"
#include "cairn/frontend/depth_clusters.h"
#include "cairn/frontend/features.h"
#include "cairn/frontend/landmark_cluster.h"
#include "cairn/graph/constraint.h"
#include "cairn/graph/pose.h"

namespace cairn {

/// A keyframe: its pose estimate, its extracted features (what place recognition needs:
/// keypoints with descriptors, depth keypoints, landmark clusters), its colour and depth images
/// while the store keeps them, and the constraint from its predecessor (T_from_to with from =
/// previous keyframe id, to = this id; absent for the first).
struct OdometryKeyframe {
  int id = 0;
  double timestamp = 0;  // seconds
  Pose3 T_world_camera;
  FeatureSet features;
  FeatureSet depth_features;
  std::vector<LandmarkCluster> clusters;
  PinholeCamera camera;
  // Colour (CV_8UC3 BGR or CV_8UC1) and depth (CV_32FC1 metres); empty once the store has released
  // them (KeyframeStoreOptions::keyframes_with_images). `features` and `depth_features` are empty
  // once the store has released them for its byte budget (KeyframeStoreOptions::max_bytes); the
  // clusters' centroids and extents stay (their keypoint indices then point into nothing).
  cv::Mat image;
  cv::Mat depth;
  std::optional<Constraint3> constraint_from_previous;
  bool constraint_is_fallback = false;
  // Constraints from earlier keyframes of the covisibility window (from = that keyframe's id,
  // to = this id), besides constraint_from_previous (covisibility.h).
  std::vector<Constraint3> covisibility_constraints;

  bool HasImages() const { return !image.empty(); }
  bool HasFeatures() const { return !features.empty() || !depth_features.empty(); }
  /// Bytes held by the images, keypoints, descriptors and clusters (not shared headers' overhead).
  std::size_t Bytes() const;
};

struct KeyframeStoreOptions {
  // The last N keyframes keep their colour and depth images; older ones keep only their pose,
  // constraint, keypoints, descriptors and clusters (what place recognition needs). 0: none keep
  // images. At 640x480, one keyframe's images are 2.1 MB, its features about 0.3 MB (SIFT).
  std::size_t keyframes_with_images = 8;
  // Bound on Bytes(): beyond it the oldest keyframes release their keypoints and descriptors
  // (oldest first; the last keyframe always keeps them). 256 MiB hold the features of about 800
  // SIFT keyframes. 0: no bound.
  std::size_t max_bytes = std::size_t{256} << 20;
};

/// The keyframes of one run, in id order (ids 0, 1, 2, ...). Memory: the images of at most
/// keyframes_with_images keyframes and, within max_bytes, the newest keyframes' features; every
/// keyframe keeps its pose, constraint and clusters.
class KeyframeStore {
 public:
  explicit KeyframeStore(const KeyframeStoreOptions& options = {}) : options_(options) {}

  /// Appends a keyframe (its id must be size(); throws InputError otherwise); releases the images
  /// and features of those beyond the bounds.
  void Add(OdometryKeyframe keyframe);
  const std::vector<OdometryKeyframe>& All() const { return keyframes_; }
  const OdometryKeyframe& back() const { return keyframes_.back(); }
  bool empty() const { return keyframes_.empty(); }
  /// Sets keyframe `id`'s T_world_camera; throws InputError for an id not in the store.
  void SetPose(int id, const Pose3& T_world_camera);
  std::size_t size() const { return keyframes_.size(); }
  /// Sum of OdometryKeyframe::Bytes over the store (at most max_bytes, unless the last keyframe
  /// alone and the images exceed it).
  std::size_t Bytes() const { return bytes_; }
  /// Keyframes that still hold their features (the newest ones).
  std::size_t KeyframesWithFeatures() const { return keyframes_.size() - first_with_features_; }
  const KeyframeStoreOptions& options() const { return options_; }

 private:
  KeyframeStoreOptions options_;
  std::vector<OdometryKeyframe> keyframes_;
  std::size_t bytes_ = 0;
  std::size_t first_with_features_ = 0;  // keyframes before it have released their features
};

}  // namespace cairn
