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
  std::size_t bytes = MatBytes(image) + MatBytes(depth) + FeatureBytes(features) + FeatureBytes(depth_features);
  for (const LandmarkCluster& c : clusters)
    bytes += sizeof(LandmarkCluster) + c.keypoints.size() * sizeof(int) + c.boundary.size() * sizeof(cv::Point2f);
  return bytes;
}

void KeyframeStore::Add(OdometryKeyframe keyframe) {
  if (keyframe.id != static_cast<int>(keyframes_.size()))
    throw InputError("keyframe store: keyframe id " + std::to_string(keyframe.id) + ", expected " +
                     std::to_string(keyframes_.size()));
  keyframes_.push_back(std::move(keyframe));
  // Only the last keyframes_with_images keep their images: the one that just fell out of the bound.
  if (keyframes_.size() > options_.keyframes_with_images) {
    OdometryKeyframe& old = keyframes_[keyframes_.size() - 1 - options_.keyframes_with_images];
    old.image.release();
    old.depth.release();
  }
}

std::size_t KeyframeStore::Bytes() const {
  std::size_t bytes = 0;
  for (const OdometryKeyframe& k : keyframes_) bytes += k.Bytes();
  return bytes;
}

}  // namespace cairn
