#include "cairn/nodes/keyframe_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>

#include "cairn/graph/error.h"

namespace cairn::nodes {
namespace {

struct VoxelKey {
  std::int64_t x, y, z;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
  bool operator<(const VoxelKey& o) const {
    return x != o.x ? x < o.x : (y != o.y ? y < o.y : z < o.z);
  }
};

struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const {
    const auto h = static_cast<std::uint64_t>(k.x) * 73856093u ^
                   static_cast<std::uint64_t>(k.y) * 19349663u ^
                   static_cast<std::uint64_t>(k.z) * 83492791u;
    return static_cast<std::size_t>(h);
  }
};

struct VoxelSum {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::array<std::uint32_t, 3> rgb{};
  std::uint32_t count = 0;
};

}  // namespace

KeyframeCloud SampleKeyframeCloud(const Frame& frame, RobotId robot, VertexId keyframe,
                                  const MapOptions& options) {
  if (options.pixel_stride < 1) throw InputError("map: pixel_stride must be at least 1");
  KeyframeCloud cloud;
  cloud.robot = robot;
  cloud.keyframe = keyframe;
  if (frame.depth.empty()) return cloud;
  if (frame.image.size() != frame.depth.size())
    throw InputError(frame.source + ": map: image and depth sizes differ");
  const cv::Mat valid = frame.ValidMask();
  const bool colour = frame.image.type() == CV_8UC3;
  for (int v = 0; v < frame.depth.rows; v += options.pixel_stride) {
    const float* depth = frame.depth.ptr<float>(v);
    const std::uint8_t* ok = valid.ptr<std::uint8_t>(v);
    for (int u = 0; u < frame.depth.cols; u += options.pixel_stride) {
      const double z = depth[u];
      if (ok[u] == 0 || !(z >= options.min_depth && z <= options.max_depth)) continue;
      ColouredPoint p;
      p.position = frame.camera.Backproject(u, v, z).cast<float>();
      if (colour) {
        const cv::Vec3b bgr = frame.image.at<cv::Vec3b>(v, u);
        p.rgb = {bgr[2], bgr[1], bgr[0]};
      } else {
        const std::uint8_t grey = frame.image.at<std::uint8_t>(v, u);
        p.rgb = {grey, grey, grey};
      }
      cloud.points.push_back(p);
    }
  }
  return cloud;
}

ColouredCloud BuildVoxelMap(const std::vector<KeyframeCloud>& clouds, const OptimizedPoses& poses,
                            double voxel_size, MapReport* report) {
  if (!(voxel_size > 0) || !std::isfinite(voxel_size))
    throw InputError("map: voxel_size must be positive");
  std::map<KeyframeKey, Pose3> pose_of;
  for (const OptimizedPose& p : poses.poses) pose_of[{p.robot, p.keyframe}] = p.T_world_keyframe;

  MapReport r;
  std::unordered_map<VoxelKey, VoxelSum, VoxelKeyHash> voxels;
  for (const KeyframeCloud& cloud : clouds) {
    const auto it = pose_of.find({cloud.robot, cloud.keyframe});
    if (it == pose_of.end()) {
      ++r.keyframes_without_pose;
      continue;
    }
    ++r.keyframes;
    r.input_points += cloud.points.size();
    const Eigen::Matrix3d R = it->second.rotation_matrix();
    const Eigen::Vector3d t = it->second.translation;
    for (const ColouredPoint& p : cloud.points) {
      const Eigen::Vector3d w = R * p.position.cast<double>() + t;
      const VoxelKey key{static_cast<std::int64_t>(std::floor(w.x() / voxel_size)),
                         static_cast<std::int64_t>(std::floor(w.y() / voxel_size)),
                         static_cast<std::int64_t>(std::floor(w.z() / voxel_size))};
      VoxelSum& sum = voxels[key];
      sum.position += w;
      for (int k = 0; k < 3; ++k) sum.rgb[k] += p.rgb[k];
      ++sum.count;
    }
  }

  std::vector<std::pair<VoxelKey, const VoxelSum*>> ordered;
  ordered.reserve(voxels.size());
  for (const auto& [key, sum] : voxels) ordered.emplace_back(key, &sum);
  std::sort(ordered.begin(), ordered.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  ColouredCloud map;
  map.reserve(ordered.size());
  for (const auto& [key, sum] : ordered) {
    ColouredPoint p;
    p.position = (sum->position / sum->count).cast<float>();
    for (int k = 0; k < 3; ++k)
      p.rgb[k] = static_cast<std::uint8_t>((sum->rgb[k] + sum->count / 2) / sum->count);
    map.push_back(p);
  }
  r.voxels = map.size();
  if (report != nullptr) *report = r;
  return map;
}

}  // namespace cairn::nodes
