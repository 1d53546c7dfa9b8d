#pragma once
// The map of a run as a coloured point cloud: each keyframe's depth image, sampled on a pixel grid
// and coloured from its image (SampleKeyframeCloud, while the frame is at hand), transformed by the
// keyframe's optimised pose and merged in a voxel grid (BuildVoxelMap). Written with
// graph/ply_io.h.

#include <cstddef>
#include <vector>

#include "cairn/frontend/frame.h"
#include "cairn/graph/constraint.h"
#include "cairn/graph/keyframe_records.h"  // OptimizedPoses
#include "cairn/graph/ply_io.h"

namespace cairn::nodes {

struct MapOptions {
  int pixel_stride = 4;       // every n-th depth pixel in rows and columns (>= 1)
  double min_depth = 0.2;     // metres along the optical axis; nearer or farther pixels are
  double max_depth = 3.5;     //   dropped (depth noise grows with the square of the range)
  double voxel_size = 0.015;  // metres, the edge of a map voxel (> 0)
};

// One keyframe's sampled points, in its camera frame (x right, y down, z forward).
struct KeyframeCloud {
  RobotId robot = 0;
  VertexId keyframe = 0;
  ColouredCloud points;
};

// Samples the valid depth pixels of `frame` (Frame::ValidMask) every options.pixel_stride pixels
// inside [min_depth, max_depth], back-projected with frame.camera and coloured from frame.image
// (BGR or grey). Throws InputError for an options.pixel_stride < 1 or an image whose size differs
// from the depth's.
KeyframeCloud SampleKeyframeCloud(const Frame& frame, RobotId robot, VertexId keyframe,
                                  const MapOptions& options);

struct MapReport {
  std::size_t keyframes = 0;               // keyframe clouds placed in the map
  std::size_t keyframes_without_pose = 0;  // clouds whose keyframe has no optimised pose (left out)
  std::size_t input_points = 0;
  std::size_t voxels = 0;  // = points of the map
};

// The clouds in the world frame (p_world = T_world_keyframe * p_camera, with T_world_keyframe
// from `poses`), one point per occupied voxel of edge voxel_size: the mean position and the mean
// colour of the points in it. Points are ordered by voxel index (deterministic). Throws
// InputError for a voxel_size that is not positive.
ColouredCloud BuildVoxelMap(const std::vector<KeyframeCloud>& clouds, const OptimizedPoses& poses,
                            double voxel_size, MapReport* report = nullptr);

}  // namespace cairn::nodes
