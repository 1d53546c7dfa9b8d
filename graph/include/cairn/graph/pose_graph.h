#pragma once
// A pose graph: vertices (poses T_world_vertex by id), relative-pose constraints, fixed vertices.
//
// Plain data, Ceres types.h style. Two instantiations: PoseGraph3 (SE(3)) and PoseGraph2 (SE(2));
// 2D graphs stay 2D all the way through the backend. AnyPoseGraph holds either, for readers of
// files whose dimension is known only after reading.

#include <cstddef>
#include <map>
#include <set>
#include <variant>
#include <vector>

#include "cairn/graph/constraint.h"
#include "cairn/graph/pose.h"

namespace cairn {

template <class PoseT>
struct BasicPoseGraph {
  using Pose = PoseT;
  using Constraint = BasicConstraint<PoseT>;
  static constexpr int kDimension = PoseT::kDimension;

  std::map<VertexId, PoseT> vertices;  // T_world_vertex, ordered by id
  std::vector<Constraint> constraints;
  std::set<VertexId> fixed;  // vertices held constant (the gauge); empty: the backend picks one

  bool HasVertex(VertexId id) const { return vertices.count(id) != 0; }
  std::size_t NumVertices() const { return vertices.size(); }
  std::size_t NumConstraints() const { return constraints.size(); }
};

using PoseGraph3 = BasicPoseGraph<Pose3>;
using PoseGraph2 = BasicPoseGraph<Pose2>;
using AnyPoseGraph = std::variant<PoseGraph2, PoseGraph3>;

// The dimension (2 or 3) of whichever graph `graph` holds.
inline int Dimension(const AnyPoseGraph& graph) {
  return std::holds_alternative<PoseGraph2>(graph) ? 2 : 3;
}

// Connected components of the undirected graph of constraints over the vertices (isolated vertices
// are components of their own). Each component lists its vertex ids in increasing order; components
// are ordered by their smallest id.
template <class PoseT>
std::vector<std::vector<VertexId>> ConnectedComponents(const BasicPoseGraph<PoseT>& graph);

// Sets every vertex not in `keep` by composing constraints along a breadth-first spanning tree from
// the vertices in `keep` (in each connected component, from its smallest-id vertex when the
// component holds no kept vertex; that vertex keeps its pose). This is the "odometry"
// initialisation and how edge-only g2o files get initial values. Returns how many were set.
template <class PoseT>
std::size_t InitializeFromSpanningTree(BasicPoseGraph<PoseT>& graph,
                                       const std::set<VertexId>& keep);

}  // namespace cairn
