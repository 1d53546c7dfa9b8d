#include "cairn/backend/incremental_optimizer.h"
#include "cairn/backend/linear_algebra_threads.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <unordered_map>
#include <unordered_set>

#include <ceres/solver.h>

#include "cairn/graph/error.h"
#include "pose_problem.h"
#include "solver_settings.h"

namespace cairn {

template <class PoseT>
struct BasicIncrementalOptimizer<PoseT>::Impl {
  explicit Impl(const IncrementalOptions& o)
      : options(o),
        data(o.solver.objective, o.solver.loss_by_kind),
        full_problem(internal::PoseProblemData<PoseT>::ProblemOptions()) {}

  IncrementalOptions options;
  BasicPoseGraph<PoseT> graph;  // structure and measurements; poses live in `data`
  internal::PoseProblemData<PoseT> data;
  // slot -> (constraint index, neighbour slot)
  std::vector<std::vector<std::pair<std::size_t, int>>> adjacency;
  std::vector<int> touched;             // slots touched since the last update
  std::size_t constraints_in_full = 0;  // constraints already in full_problem
  ceres::Problem full_problem;
  std::unordered_set<VertexId> constant_in_full;

  // Union-find over slots, so the gauge (fixed vertices, else the smallest id of each connected
  // component) is known without walking the graph at every update.
  std::vector<int> parent;
  std::vector<VertexId> component_min_id;  // valid at roots
  std::vector<bool> component_has_fixed;   // valid at roots

  int Find(int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  }
  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    parent[b] = a;
    component_min_id[a] = std::min(component_min_id[a], component_min_id[b]);
    component_has_fixed[a] = component_has_fixed[a] || component_has_fixed[b];
  }
  bool IsGauge(int slot) {
    const VertexId id = data.IdOfSlot(slot);
    if (graph.fixed.count(id)) return true;
    const int root = Find(slot);
    return !component_has_fixed[root] && component_min_id[root] == id;
  }
};

namespace {
using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}
}  // namespace

template <class PoseT>
BasicIncrementalOptimizer<PoseT>::BasicIncrementalOptimizer(const IncrementalOptions& options) {
  std::string error;
  if (!options.solver.IsValid(&error)) throw InputError("incremental optimizer options: " + error);
  if (options.local_hops < 0) throw InputError("incremental optimizer options: local_hops < 0");
  if (options.local_max_vertices < 1)
    throw InputError("incremental optimizer options: local_max_vertices < 1");
  impl_ = std::make_unique<Impl>(options);
}

template <class PoseT>
BasicIncrementalOptimizer<PoseT>::~BasicIncrementalOptimizer() = default;

template <class PoseT>
void BasicIncrementalOptimizer<PoseT>::AddVertex(VertexId id, const PoseT& T_world_vertex) {
  if (impl_->data.HasVertex(id))
    throw InputError("vertex " + std::to_string(id) + " exists already");
  if (!internal::PoseParameters<PoseT>::AllFinite(T_world_vertex))
    throw InputError("vertex " + std::to_string(id) + " has a non-finite pose");
  impl_->data.AddVertex(id, T_world_vertex);
  impl_->graph.vertices[id] = T_world_vertex;
  impl_->adjacency.emplace_back();
  impl_->parent.push_back(static_cast<int>(impl_->parent.size()));
  impl_->component_min_id.push_back(id);
  impl_->component_has_fixed.push_back(false);
}

template <class PoseT>
void BasicIncrementalOptimizer<PoseT>::AddConstraint(const Constraint& c) {
  const std::string name = "constraint " + std::to_string(c.from) + " -> " + std::to_string(c.to);
  if (!impl_->data.HasVertex(c.from) || !impl_->data.HasVertex(c.to))
    throw InputError(name + " refers to a missing vertex");
  if (c.from == c.to) throw InputError(name + " connects a vertex to itself");
  if (!internal::PoseParameters<PoseT>::AllFinite(c.T_from_to) || !c.information.allFinite())
    throw InputError(name + " has non-finite values");
  const std::size_t k = impl_->data.AddConstraint(c);
  impl_->graph.constraints.push_back(c);
  const auto [a, b] = impl_->data.Ends(k);
  impl_->adjacency[a].emplace_back(k, b);
  impl_->adjacency[b].emplace_back(k, a);
  impl_->touched.push_back(a);
  impl_->touched.push_back(b);
  impl_->Union(a, b);
}

template <class PoseT>
void BasicIncrementalOptimizer<PoseT>::SetFixed(VertexId id) {
  if (!impl_->data.HasVertex(id))
    throw InputError("SetFixed: unknown vertex " + std::to_string(id));
  impl_->graph.fixed.insert(id);
  const int slot = static_cast<int>(
      std::find(impl_->data.VertexIds().begin(), impl_->data.VertexIds().end(), id) -
      impl_->data.VertexIds().begin());
  impl_->component_has_fixed[impl_->Find(slot)] = true;
}

template <class PoseT>
UpdateSummary BasicIncrementalOptimizer<PoseT>::Update(UpdateMode mode) {
  Impl& m = *impl_;
  UpdateSummary summary;
  summary.mode = mode;
  const auto start = Clock::now();
  const ScopedLinearAlgebraThreads linear_algebra_threads(m.options.solver.num_threads);

  ceres::Solver::Options solver_options = internal::MakeSolverOptions(m.options.solver);
  ceres::Solver::Summary ceres_summary;

  if (mode == UpdateMode::kFull) {
    std::set<VertexId> gauge;
    for (int slot = 0; slot < static_cast<int>(m.data.NumVertices()); ++slot)
      if (m.IsGauge(slot)) gauge.insert(m.data.IdOfSlot(slot));
    for (; m.constraints_in_full < m.data.NumConstraints(); ++m.constraints_in_full)
      m.data.AddResidualTo(m.full_problem, m.constraints_in_full);
    // Re-apply the gauge: components may have merged since the last full update.
    for (auto it = m.constant_in_full.begin(); it != m.constant_in_full.end();) {
      if (!gauge.count(*it)) {
        m.full_problem.SetParameterBlockVariable(m.data.Block(*it));
        it = m.constant_in_full.erase(it);
      } else {
        ++it;
      }
    }
    for (VertexId id : gauge) {
      double* block = m.data.Block(id);
      if (m.full_problem.HasParameterBlock(block) && !m.constant_in_full.count(id)) {
        m.full_problem.SetParameterBlockConstant(block);
        m.constant_in_full.insert(id);
      }
    }
    summary.residuals = m.full_problem.NumResidualBlocks();
    summary.free_poses = m.full_problem.NumParameterBlocks() - m.constant_in_full.size();
    if (summary.residuals > 0) ceres::Solve(solver_options, &m.full_problem, &ceres_summary);
  } else {
    if (m.touched.empty()) {
      summary.termination = OptimizationTermination::kNothingToDo;
      return summary;
    }
    // Breadth-first window around the touched vertices, nearest first, bounded in size.
    std::unordered_map<int, int> depth;
    std::deque<int> queue;
    std::vector<int> window;
    for (int s : m.touched) {
      if (depth.emplace(s, 0).second) queue.push_back(s);
    }
    while (!queue.empty() && window.size() < m.options.local_max_vertices) {
      const int v = queue.front();
      queue.pop_front();
      window.push_back(v);
      if (depth[v] >= m.options.local_hops) continue;
      for (const auto& [k, w] : m.adjacency[v]) {
        (void)k;
        if (depth.emplace(w, depth[v] + 1).second) queue.push_back(w);
      }
    }
    std::unordered_set<int> free_slots;
    for (int v : window)
      if (!m.IsGauge(v)) free_slots.insert(v);
    ceres::Problem problem(m.data.ProblemOptions());
    std::unordered_set<std::size_t> added;
    for (int v : free_slots) {
      for (const auto& [k, w] : m.adjacency[v]) {
        (void)w;
        if (added.insert(k).second) m.data.AddResidualTo(problem, k);
      }
    }
    // Everything in the problem that is not free is held constant.
    std::vector<double*> blocks;
    problem.GetParameterBlocks(&blocks);
    std::unordered_set<const double*> free_blocks;
    for (int v : free_slots) free_blocks.insert(m.data.Block(m.data.IdOfSlot(v)));
    for (double* block : blocks)
      if (!free_blocks.count(block)) problem.SetParameterBlockConstant(block);
    summary.residuals = added.size();
    summary.free_poses = free_slots.size();
    solver_options.max_num_iterations = m.options.local_max_iterations;
    if (!free_slots.empty() && !added.empty())
      ceres::Solve(solver_options, &problem, &ceres_summary);
    m.touched.clear();
  }

  if (!ceres_summary.iterations.empty()) {
    summary.iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
    summary.initial_objective = 2.0 * ceres_summary.initial_cost;
    summary.final_objective = 2.0 * ceres_summary.final_cost;
    summary.termination = internal::TerminationOf(ceres_summary.termination_type);
    summary.usable = ceres_summary.IsSolutionUsable();
  } else {
    summary.termination = OptimizationTermination::kNothingToDo;
  }
  if (mode == UpdateMode::kFull) m.touched.clear();
  summary.seconds = SecondsSince(start);
  return summary;
}

template <class PoseT>
bool BasicIncrementalOptimizer<PoseT>::HasVertex(VertexId id) const {
  return impl_->data.HasVertex(id);
}

template <class PoseT>
PoseT BasicIncrementalOptimizer<PoseT>::Pose(VertexId id) const {
  if (!impl_->data.HasVertex(id)) throw InputError("unknown vertex " + std::to_string(id));
  return impl_->data.Pose(id);
}

template <class PoseT>
std::size_t BasicIncrementalOptimizer<PoseT>::NumVertices() const {
  return impl_->data.NumVertices();
}

template <class PoseT>
std::size_t BasicIncrementalOptimizer<PoseT>::NumConstraints() const {
  return impl_->data.NumConstraints();
}

template <class PoseT>
double BasicIncrementalOptimizer<PoseT>::Objective() const {
  return impl_->data.Objective();
}

template <class PoseT>
BasicPoseGraph<PoseT> BasicIncrementalOptimizer<PoseT>::Graph() const {
  BasicPoseGraph<PoseT> graph = impl_->graph;
  for (auto& [id, pose] : graph.vertices) pose = impl_->data.Pose(id);
  return graph;
}

template class BasicIncrementalOptimizer<Pose3>;
template class BasicIncrementalOptimizer<Pose2>;

}  // namespace cairn
