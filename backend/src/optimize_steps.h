#pragma once
// The steps of Optimize that both engines share, and the sparse engine's driver. Internal.

#include <set>

#include "cairn/backend/optimizer.h"

namespace cairn::internal {

// Runs options.initialization on `graph` with `gauge` held, timing it into summary.init_seconds.
template <class PoseT>
void RunInitialization(BasicPoseGraph<PoseT>& graph, const OptimizerOptions& options,
                       const std::set<VertexId>& gauge, OptimizationSummary& summary);

// Optimize for a validated 2D graph with the sparse Levenberg-Marquardt engine (sparse_lm_2d.h):
// fills every field of `summary` the Ceres path fills, from input_objective on.
void OptimizeWithSparseLm(PoseGraph2& graph, const OptimizerOptions& options,
                          const std::set<VertexId>& gauge, OptimizationSummary& summary);

}  // namespace cairn::internal
