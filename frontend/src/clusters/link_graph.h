#pragma once
// Internal to the landmark clustering, exposed for its tests: steps 3 and 4 of seed 000
// Sect. 3.2.1 (nearest-neighbour links between depth keypoints along depth-continuous segments)
// and the membership rule (Eq. 7: at least min_connections links inside the cluster).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "segment_check.h"

namespace cairn::clusters {

/// A depth keypoint that survived the background subtraction (step 1).
struct DepthNode {
  int feature = -1;  // index into the depth FeatureSet
  // Where the node's depth was read (DepthUnder's source pixel: the keypoint's pixel, or the
  // foreground neighbour that lent it its depth); segments start here.
  Eigen::Vector2f pixel = Eigen::Vector2f::Zero();
  float z = 0.0F;  // metres (DepthUnder)
  // Further keypoints that read their depth at the same pixel (SIFT repeats a keypoint for each
  // dominant orientation); they share the node, so that a keypoint is not its own neighbour.
  std::vector<int> duplicates;
  // The depth-continuous region the node lies in (depth_regions.h; 0 = none or not computed).
  int region = 0;
};

struct LinkOptions {
  float window_initial_px = 8.0F;  // half-side r of the square search window
  float window_step_px = 8.0F;
  float window_max_px = 160.0F;
  int links_per_keypoint = 3;
  int min_connections = 2;
  int min_cluster_members = 3;
  // true: two nodes are connected when they lie in the same depth-continuous region (DepthNode::
  // region > 0); false: when the segment between them passes the step-4 test (CheckSegment).
  bool link_by_region = false;
  SegmentTestOptions segment;
};

struct LinkGraph {
  // links[i]: the nodes linked to node i (undirected, sorted), after the pruning: every node left
  // in a cluster has at least min_connections links, all inside its cluster.
  std::vector<std::vector<int>> links;
  // Connected components with at least min_cluster_members nodes, each sorted; in order of their
  // smallest node.
  std::vector<std::vector<int>> clusters;
  int segments_tested = 0;
  int segments_linked = 0;
  int pruned = 0;  // nodes that had links but fewer than min_connections in the end
};

/// A kd-tree (nanoflann) over the nodes' pixels.
class PixelIndex {
 public:
  explicit PixelIndex(const std::vector<DepthNode>& nodes);
  ~PixelIndex();
  PixelIndex(const PixelIndex&) = delete;
  PixelIndex& operator=(const PixelIndex&) = delete;
  /// Nodes within Euclidean distance `radius` of `pixel` (unsorted).
  std::vector<int> WithinRadius(const Eigen::Vector2f& pixel, float radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A neighbour in the square search window, at Chebyshev distance `half_side` (the smallest window
/// half-side that holds it).
struct WindowNeighbour {
  int node;
  float half_side;
};

/// The nodes within a window of half-side `max_half_side` around node i, nearest first.
std::vector<WindowNeighbour> NeighboursByDistance(const PixelIndex& index,
                                                  const std::vector<DepthNode>& nodes, int i,
                                                  float max_half_side);

/// Keypoints of the depth image come in clumps (SIFT finds a corner at several scales and
/// orientations); a clump is one sample point of the surface, not a cluster of its own. Nodes
/// within `radius_px` of an earlier node and within `max_depth_difference_m` of its depth (never
/// across a step) are folded into it (their features become its duplicates).
std::vector<DepthNode> MergeCloseNodes(const std::vector<DepthNode>& nodes, float radius_px,
                                       float max_depth_difference_m);

/// Steps 3-4 and the membership rule on the surviving depth keypoints.
LinkGraph LinkDepthKeypoints(const std::vector<DepthNode>& nodes, const DepthView& view,
                             const LinkOptions& options);

}  // namespace cairn::clusters
