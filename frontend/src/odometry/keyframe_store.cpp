#include "cairn/frontend/odometry_keyframe.h"

#include <string>
#include <utility>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

std::size_t MatBytes(const cv::Mat& m) { return m.empty() ? 0 : m.total() * m.elemSize(); }

std::size_t FeatureBytes(const FeatureSet& f) {
  return f.keypoints.size() * sizeof(Keypoint) + MatBytes(f.descriptors);
}

}  // namespace

std::size_t OdometryKeyframe::Bytes() const {
  std::size_t bytes =
      MatBytes(image) + MatBytes(depth) + FeatureBytes(features) + FeatureBytes(depth_features);
  for (const LandmarkCluster& c : clusters)
    bytes += sizeof(LandmarkCluster) + (c.keypoints.size() + c.depth_members.size()) * sizeof(int) +
             c.boundary.size() * sizeof(cv::Point2f);
  return bytes;
}

void KeyframeStore::Add(OdometryKeyframe keyframe) {
  if (keyframe.id != static_cast<int>(keyframes_.size()))
    throw InputError("keyframe store: keyframe id " + std::to_string(keyframe.id) + ", expected " +
                     std::to_string(keyframes_.size()));
  bytes_ += keyframe.Bytes();
  keyframes_.push_back(std::move(keyframe));
  // Only the last keyframes_with_images keep their images: the one that just fell out of the bound.
  if (keyframes_.size() > options_.keyframes_with_images) {
    OdometryKeyframe& old = keyframes_[keyframes_.size() - 1 - options_.keyframes_with_images];
    const std::size_t before = old.Bytes();
    old.image.release();
    old.depth.release();
    bytes_ -= before - old.Bytes();
  }
  // The byte budget: the oldest keyframes release their keypoints and descriptors.
  while (options_.max_bytes > 0 && bytes_ > options_.max_bytes &&
         first_with_features_ + 1 < keyframes_.size()) {
    OdometryKeyframe& old = keyframes_[first_with_features_++];
    const std::size_t before = old.Bytes();
    old.features = FeatureSet{old.features.kind, {}, cv::Mat()};
    old.depth_features = FeatureSet{old.depth_features.kind, {}, cv::Mat()};
    bytes_ -= before - old.Bytes();
  }
}

void KeyframeStore::SetPose(int id, const Pose3& T_world_camera) {
  if (id < 0 || id >= static_cast<int>(keyframes_.size()))
    throw InputError("keyframe store: no keyframe " + std::to_string(id) + " (the store has " +
                     std::to_string(keyframes_.size()) + ")");
  keyframes_[static_cast<std::size_t>(id)].T_world_camera = T_world_camera;
}

}  // namespace cairn
