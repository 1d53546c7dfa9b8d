#include "cairn/graph/pose_graph.h"

#include <algorithm>
#include <deque>
#include <unordered_map>

namespace cairn {
namespace {

// Adjacency: for each vertex, (constraint index, neighbour) pairs.
template <class PoseT>
std::unordered_map<VertexId, std::vector<std::pair<std::size_t, VertexId>>> Adjacency(
    const BasicPoseGraph<PoseT>& graph) {
  std::unordered_map<VertexId, std::vector<std::pair<std::size_t, VertexId>>> adjacency;
  adjacency.reserve(graph.vertices.size());
  for (std::size_t k = 0; k < graph.constraints.size(); ++k) {
    const auto& c = graph.constraints[k];
    adjacency[c.from].emplace_back(k, c.to);
    adjacency[c.to].emplace_back(k, c.from);
  }
  return adjacency;
}

}  // namespace

template <class PoseT>
std::vector<std::vector<VertexId>> ConnectedComponents(const BasicPoseGraph<PoseT>& graph) {
  const auto adjacency = Adjacency(graph);
  std::unordered_map<VertexId, bool> seen;
  seen.reserve(graph.vertices.size());
  std::vector<std::vector<VertexId>> components;
  for (const auto& [root, pose] : graph.vertices) {
    (void)pose;
    if (seen[root]) continue;
    std::vector<VertexId> component;
    std::deque<VertexId> queue{root};
    seen[root] = true;
    while (!queue.empty()) {
      const VertexId v = queue.front();
      queue.pop_front();
      component.push_back(v);
      const auto it = adjacency.find(v);
      if (it == adjacency.end()) continue;
      for (const auto& [k, w] : it->second) {
        (void)k;
        if (!graph.HasVertex(w) || seen[w]) continue;
        seen[w] = true;
        queue.push_back(w);
      }
    }
    std::sort(component.begin(), component.end());
    components.push_back(std::move(component));
  }
  return components;
}

template <class PoseT>
std::size_t InitializeFromSpanningTree(BasicPoseGraph<PoseT>& graph,
                                       const std::set<VertexId>& keep) {
  const auto adjacency = Adjacency(graph);
  std::unordered_map<VertexId, bool> done;
  done.reserve(graph.vertices.size());
  std::size_t set_count = 0;
  auto grow = [&](std::deque<VertexId> queue) {
    while (!queue.empty()) {
      const VertexId v = queue.front();
      queue.pop_front();
      const auto it = adjacency.find(v);
      if (it == adjacency.end()) continue;
      for (const auto& [k, w] : it->second) {
        if (!graph.HasVertex(w) || done[w]) continue;
        const auto& c = graph.constraints[k];
        const PoseT& T_world_v = graph.vertices.at(v);
        // c measures T_from_to; walk it forwards or backwards.
        graph.vertices[w] =
            (c.from == v) ? T_world_v * c.T_from_to : T_world_v * c.T_from_to.inverse();
        done[w] = true;
        ++set_count;
        queue.push_back(w);
      }
    }
  };
  std::deque<VertexId> seeds;
  for (VertexId id : keep) {
    if (graph.HasVertex(id)) {
      done[id] = true;
      seeds.push_back(id);
    }
  }
  grow(seeds);
  for (const auto& entry : graph.vertices) {
    if (done[entry.first]) continue;
    done[entry.first] = true;
    grow({entry.first});
  }
  return set_count;
}

template std::vector<std::vector<VertexId>> ConnectedComponents(const PoseGraph3&);
template std::vector<std::vector<VertexId>> ConnectedComponents(const PoseGraph2&);
template std::size_t InitializeFromSpanningTree(PoseGraph3&, const std::set<VertexId>&);
template std::size_t InitializeFromSpanningTree(PoseGraph2&, const std::set<VertexId>&);

}  // namespace cairn
