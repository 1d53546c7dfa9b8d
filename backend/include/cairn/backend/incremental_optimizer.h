#pragma once
// Incremental pose-graph optimisation for a running system (the DDS backend service): vertices and
// constraints are added as they arrive, and each update re-optimises warm-started from the current
// estimate, either
//  - kLocal: only the poses within `local_hops` constraint hops of the vertices touched since the
//  last
//    update (at most `local_max_vertices` of them, nearest first) are free; every constraint
//    touching them enters, its other end held constant. Cost grows with the window, not with the
//    graph — the update for odometry at frame rate;
//  - kFull: every pose is free (except the gauge), the whole graph is solved — after a loop
//  closure.
// Not thread-safe: call from one thread (the service runs full solves on a thread of its own).

#include <cstddef>
#include <memory>
#include <string>

#include "cairn/backend/optimizer.h"
#include "cairn/graph/pose_graph.h"

namespace cairn {

enum class UpdateMode { kLocal, kFull };

struct IncrementalOptions {
  OptimizerOptions solver;  // objective, losses, threads, tolerances; initialization unused
  int local_hops = 3;       // radius of the local window in constraint hops
  std::size_t local_max_vertices = 64;
  int local_max_iterations = 10;
};

struct UpdateSummary {
  UpdateMode mode = UpdateMode::kLocal;
  std::size_t free_poses = 0;  // poses optimised in this update
  std::size_t residuals = 0;   // constraints in this update's problem
  int iterations = 0;
  double seconds = 0.0;
  double initial_objective = 0.0;  // over this update's constraints
  double final_objective = 0.0;
  OptimizationTermination termination = OptimizationTermination::kNothingToDo;
  bool usable = true;
};

template <class PoseT>
class BasicIncrementalOptimizer {
 public:
  using Constraint = BasicConstraint<PoseT>;

  explicit BasicIncrementalOptimizer(const IncrementalOptions& options = {});
  ~BasicIncrementalOptimizer();
  BasicIncrementalOptimizer(const BasicIncrementalOptimizer&) = delete;
  BasicIncrementalOptimizer& operator=(const BasicIncrementalOptimizer&) = delete;

  // Adds a vertex with its initial estimate T_world_vertex. Throws InputError if the id exists or
  // the pose is not finite.
  void AddVertex(VertexId id, const PoseT& T_world_vertex);
  // Adds a constraint between existing vertices. Throws InputError (and changes nothing) on a
  // missing end, a self-loop or non-finite values.
  void AddConstraint(const Constraint& constraint);
  // Holds a vertex constant from now on (in addition to one gauge vertex per connected component).
  void SetFixed(VertexId id);

  // Re-optimises. A kLocal update with nothing added since the last update does nothing.
  UpdateSummary Update(UpdateMode mode);

  bool HasVertex(VertexId id) const;
  PoseT Pose(VertexId id) const;  // throws InputError for an unknown id
  std::size_t NumVertices() const;
  std::size_t NumConstraints() const;
  // Objective (objective.h) over all constraints at the current estimate.
  double Objective() const;
  // A copy of the graph with the current estimates.
  BasicPoseGraph<PoseT> Graph() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

using IncrementalOptimizer3 = BasicIncrementalOptimizer<Pose3>;
using IncrementalOptimizer2 = BasicIncrementalOptimizer<Pose2>;

}  // namespace cairn
