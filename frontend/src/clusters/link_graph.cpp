#include "link_graph.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include <nanoflann.hpp>

namespace cairn::clusters {

// nanoflann's dataset adaptor over the nodes' pixels.
struct PixelIndex::Impl {
  struct Cloud {
    const std::vector<DepthNode>* nodes;
    std::size_t kdtree_get_point_count() const { return nodes->size(); }
    float kdtree_get_pt(std::size_t index, std::size_t dim) const {
      return (*nodes)[index].pixel[static_cast<Eigen::Index>(dim)];
    }
    template <class BoundingBox>
    bool kdtree_get_bbox(BoundingBox& /*box*/) const {
      return false;  // let nanoflann compute it
    }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>,
                                                   Cloud, 2, std::uint32_t>;

  explicit Impl(const std::vector<DepthNode>& nodes) : cloud{&nodes} {
    // nanoflann refuses to build over no points.
    if (!nodes.empty())
      tree = std::make_unique<Tree>(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  }
  Cloud cloud;
  std::unique_ptr<Tree> tree;
};

PixelIndex::PixelIndex(const std::vector<DepthNode>& nodes)
    : impl_(std::make_unique<Impl>(nodes)) {}
PixelIndex::~PixelIndex() = default;

std::vector<int> PixelIndex::WithinRadius(const Eigen::Vector2f& pixel, float radius) const {
  std::vector<int> found;
  if (!impl_->tree) return found;
  std::vector<std::pair<std::uint32_t, float>> matches;
  const float query[2] = {pixel.x(), pixel.y()};
  impl_->tree->radiusSearch(query, radius * radius, matches,
                            nanoflann::SearchParams(32, 0.0F, false));
  found.reserve(matches.size());
  for (const auto& match : matches) found.push_back(static_cast<int>(match.first));
  return found;
}

namespace {

float Chebyshev(const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

void AddLink(std::vector<std::vector<int>>& links, int i, int j) {
  auto insert_sorted = [](std::vector<int>& list, int value) {
    const auto at = std::lower_bound(list.begin(), list.end(), value);
    if (at == list.end() || *at != value) list.insert(at, value);
  };
  insert_sorted(links[i], j);
  insert_sorted(links[j], i);
}

// The seed's choice of "the nearest neighbour" among the window's keypoints (step 4): the smallest
// change in depth from the start keypoint plus the smallest variation of the samples in between.
struct ScoredNeighbour {
  int node;
  float score;
};

// Checks the segments i -> candidates and appends the linked ones, scored, to `accepted`.
void ScoreCandidates(const std::vector<DepthNode>& nodes, const DepthView& view, int i,
                     const std::vector<int>& candidates, const LinkOptions& options,
                     LinkGraph* graph, std::vector<ScoredNeighbour>* accepted) {
  for (int j : candidates) {
    if (options.link_by_region) {
      // The region decides connectivity; the rank is the change in depth (Eq. 4-5's end points).
      ++graph->segments_tested;
      if (nodes[i].region <= 0 || nodes[j].region != nodes[i].region) continue;
      ++graph->segments_linked;
      accepted->push_back({j, std::abs(nodes[i].z - nodes[j].z)});
      continue;
    }
    const SegmentCheck check =
        CheckSegment(view, nodes[i].pixel, nodes[i].z, nodes[j].pixel, nodes[j].z, options.segment);
    ++graph->segments_tested;
    if (!check.Linked()) continue;
    ++graph->segments_linked;
    accepted->push_back({j, std::abs(nodes[i].z - nodes[j].z) + check.mean_deviation_m});
  }
}

std::vector<int> Best(std::vector<ScoredNeighbour> accepted, int count) {
  std::stable_sort(
      accepted.begin(), accepted.end(),
      [](const ScoredNeighbour& a, const ScoredNeighbour& b) { return a.score < b.score; });
  std::vector<int> best;
  for (std::size_t k = 0; k < accepted.size() && static_cast<int>(k) < count; ++k)
    best.push_back(accepted[k].node);
  return best;
}

// Steps 3 and 4 for node i: the square window grows ring by ring (half-side window_initial_px,
// + window_step_px, ... window_max_px) until it holds links_per_keypoint neighbours among
// `candidates` (sorted nearest first) reached along depth-continuous segments; returns all the
// neighbours accepted in that window, scored.
std::vector<ScoredNeighbour> GrowAndCheck(const std::vector<DepthNode>& nodes,
                                          const DepthView& view, int i,
                                          const std::vector<WindowNeighbour>& candidates,
                                          const LinkOptions& options, LinkGraph* graph) {
  std::vector<ScoredNeighbour> accepted;
  std::size_t next = 0;
  float r = std::min(options.window_initial_px, options.window_max_px);
  while (next < candidates.size()) {
    std::vector<int> ring;
    for (; next < candidates.size() && candidates[next].half_side <= r; ++next)
      ring.push_back(candidates[next].node);
    ScoreCandidates(nodes, view, i, ring, options, graph, &accepted);
    if (static_cast<int>(accepted.size()) >= options.links_per_keypoint ||
        r >= options.window_max_px)
      break;
    r = std::min(r + options.window_step_px, options.window_max_px);
  }
  return accepted;
}

// The membership rule: repeatedly remove nodes with fewer than min_connections links (removing one
// can drop a neighbour below the minimum), leaving the graph's min_connections-core.
void PruneWeakMembers(std::vector<std::vector<int>>& links, int min_connections) {
  const int n = static_cast<int>(links.size());
  std::vector<int> queue;
  std::vector<bool> removed(n, false);
  for (int i = 0; i < n; ++i)
    if (static_cast<int>(links[i].size()) < min_connections) {
      queue.push_back(i);
      removed[i] = true;
    }
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    for (int j : links[i]) {
      auto& other = links[j];
      other.erase(std::remove(other.begin(), other.end(), i), other.end());
      if (!removed[j] && static_cast<int>(other.size()) < min_connections) {
        removed[j] = true;
        queue.push_back(j);
      }
    }
    links[i].clear();
  }
}

// Pruned nodes are left without links; they form no cluster unless no links are required.
std::vector<std::vector<int>> ConnectedComponents(const std::vector<std::vector<int>>& links,
                                                  int min_members, bool keep_isolated) {
  const int n = static_cast<int>(links.size());
  std::vector<bool> seen(n, false);
  std::vector<std::vector<int>> components;
  for (int start = 0; start < n; ++start) {
    if (seen[start] || (links[start].empty() && !keep_isolated)) continue;
    seen[start] = true;
    std::vector<int> component{start};
    for (std::size_t k = 0; k < component.size(); ++k)
      for (int j : links[component[k]])
        if (!seen[j]) {
          seen[j] = true;
          component.push_back(j);
        }
    if (static_cast<int>(component.size()) < std::max(min_members, 1)) continue;
    std::sort(component.begin(), component.end());
    components.push_back(std::move(component));
  }
  return components;
}

}  // namespace

std::vector<WindowNeighbour> NeighboursByDistance(const PixelIndex& index,
                                                  const std::vector<DepthNode>& nodes, int i,
                                                  float max_half_side) {
  // One radius search covers the largest window (its circumscribed circle); growing the square is
  // then a matter of how far down the Chebyshev-sorted list to go.
  const Eigen::Vector2f& centre = nodes[i].pixel;
  std::vector<WindowNeighbour> around;
  for (int j : index.WithinRadius(centre, max_half_side * std::sqrt(2.0F))) {
    if (j == i) continue;
    const float d = Chebyshev(centre, nodes[j].pixel);
    if (d <= max_half_side) around.push_back({j, d});
  }
  std::sort(around.begin(), around.end(), [](const WindowNeighbour& a, const WindowNeighbour& b) {
    return a.half_side < b.half_side || (a.half_side == b.half_side && a.node < b.node);
  });
  return around;
}

std::vector<DepthNode> MergeCloseNodes(const std::vector<DepthNode>& nodes, float radius_px,
                                       float max_depth_difference_m) {
  if (radius_px <= 0.0F) return nodes;
  const PixelIndex index(nodes);
  std::vector<bool> merged_away(nodes.size(), false);
  std::vector<DepthNode> merged;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (merged_away[i]) continue;
    DepthNode node = nodes[i];
    std::vector<int> close = index.WithinRadius(nodes[i].pixel, radius_px);
    std::sort(close.begin(), close.end());
    for (int j : close) {
      if (j <= static_cast<int>(i) || merged_away[j]) continue;
      if (std::abs(nodes[j].z - node.z) > max_depth_difference_m) continue;
      merged_away[j] = true;
      node.duplicates.push_back(nodes[j].feature);
      node.duplicates.insert(node.duplicates.end(), nodes[j].duplicates.begin(),
                             nodes[j].duplicates.end());
    }
    merged.push_back(std::move(node));
  }
  return merged;
}

LinkGraph LinkDepthKeypoints(const std::vector<DepthNode>& nodes, const DepthView& view,
                             const LinkOptions& options) {
  const int n = static_cast<int>(nodes.size());
  LinkGraph graph;
  graph.links.assign(nodes.size(), {});
  const PixelIndex index(nodes);
  // Region growing as in the seed: from a start keypoint, link the best depth-continuous
  // neighbours found in the growing window and continue from each of them; the window grows until
  // it holds keypoints not yet in a cluster, so a cluster spreads over its surface. The seed's
  // random starting points are replaced by the keypoints in order, which keeps the result
  // deterministic.
  std::vector<int> grown_from(nodes.size(), -1);  // the region each node joined
  for (int start = 0; start < n; ++start) {
    if (grown_from[start] >= 0) continue;
    grown_from[start] = start;
    std::vector<int> region{start};
    for (std::size_t q = 0; q < region.size(); ++q) {
      const int i = region[q];
      // Candidates: keypoints in no region yet, and members of this one not linked to i yet (Eq. 7
      // counts a member's connections to the others).
      std::vector<WindowNeighbour> candidates;
      for (const WindowNeighbour& w :
           NeighboursByDistance(index, nodes, i, options.window_max_px)) {
        const bool fresh = grown_from[w.node] < 0;
        const bool member =
            grown_from[w.node] == start &&
            !std::binary_search(graph.links[i].begin(), graph.links[i].end(), w.node);
        if (fresh || member) candidates.push_back(w);
      }
      std::vector<ScoredNeighbour> fresh, members;
      for (const ScoredNeighbour& s : GrowAndCheck(nodes, view, i, candidates, options, &graph))
        (grown_from[s.node] < 0 ? fresh : members).push_back(s);
      for (int j : Best(std::move(fresh), options.links_per_keypoint)) {
        AddLink(graph.links, i, j);
        grown_from[j] = start;
        region.push_back(j);
      }
      for (int j : Best(std::move(members), options.links_per_keypoint)) AddLink(graph.links, i, j);
    }
  }
  std::vector<bool> had_links(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) had_links[i] = !graph.links[i].empty();
  PruneWeakMembers(graph.links, options.min_connections);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    graph.pruned += had_links[i] && graph.links[i].empty() ? 1 : 0;
  graph.clusters =
      ConnectedComponents(graph.links, options.min_cluster_members, options.min_connections <= 0);
  return graph;
}

}  // namespace cairn::clusters
