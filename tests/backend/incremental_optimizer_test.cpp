// Incremental optimisation: a graph replayed constraint by constraint with local updates, then one
// full update, reaches the batch optimum; local windows stay bounded; bad input changes nothing.

#include <algorithm>

#include <gtest/gtest.h>

#include "cairn/backend/incremental_optimizer.h"
#include "cairn/datasets/synthetic_graph.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

PoseGraph3 Sphere(std::size_t poses, std::uint64_t seed) {
  SyntheticGraphOptions o;
  o.poses = poses;
  o.seed = seed;
  return std::get<PoseGraph3>(GenerateSyntheticGraph(o).noisy);
}

// Replays `graph` in the order a robot would produce it: vertex k arrives with its odometry edge,
// loop edges arrive when their later vertex does.
template <class PoseT>
void Replay(const BasicPoseGraph<PoseT>& graph, BasicIncrementalOptimizer<PoseT>& inc,
            std::size_t max_local_free, bool* window_bounded) {
  auto constraints = graph.constraints;
  std::stable_sort(constraints.begin(), constraints.end(), [](const auto& a, const auto& b) {
    return std::max(a.from, a.to) < std::max(b.from, b.to);
  });
  inc.AddVertex(graph.vertices.begin()->first, graph.vertices.begin()->second);
  for (const auto& c : constraints) {
    if (!inc.HasVertex(c.to)) inc.AddVertex(c.to, inc.Pose(c.from) * c.T_from_to);
    if (!inc.HasVertex(c.from)) inc.AddVertex(c.from, inc.Pose(c.to) * c.T_from_to.inverse());
    inc.AddConstraint(c);
    const UpdateSummary s = inc.Update(UpdateMode::kLocal);
    EXPECT_TRUE(s.usable);
    if (s.free_poses > max_local_free) *window_bounded = false;
  }
}

TEST(IncrementalOptimizer, LocalReplayThenFullUpdateReachesTheBatchOptimum) {
  const PoseGraph3 graph = Sphere(600, 21);
  // Both solved to a tight tolerance, so that "the same minimum" can be checked on the poses.
  OptimizerOptions tight;
  tight.function_tolerance = 1e-12;
  PoseGraph3 batch = graph;
  const OptimizationSummary batch_summary = Optimize(batch, tight);
  ASSERT_TRUE(batch_summary.usable);

  IncrementalOptions options;
  options.solver = tight;
  options.local_max_vertices = 40;
  IncrementalOptimizer3 inc(options);
  bool bounded = true;
  Replay(graph, inc, options.local_max_vertices, &bounded);
  EXPECT_TRUE(bounded) << "a local update freed more poses than local_max_vertices";
  EXPECT_EQ(inc.NumVertices(), graph.NumVertices());
  EXPECT_EQ(inc.NumConstraints(), graph.NumConstraints());

  const double after_local = inc.Objective();
  const UpdateSummary full = inc.Update(UpdateMode::kFull);
  EXPECT_TRUE(full.usable);
  EXPECT_EQ(full.free_poses, graph.NumVertices() - 1);
  EXPECT_LE(inc.Objective(), after_local);
  // Same minimum as the batch solve (the gauge is vertex 0 in both).
  EXPECT_NEAR(inc.Objective(), batch_summary.final_objective, 1e-6 * batch_summary.final_objective);
  const PoseGraph3 result = inc.Graph();
  double max_difference = 0.0;
  for (const auto& [id, pose] : batch.vertices)
    max_difference =
        std::max(max_difference, (pose.translation - result.vertices.at(id).translation).norm());
  EXPECT_LT(max_difference, 1e-4);
}

TEST(IncrementalOptimizer, TwoRobotsAreEachAnchoredUntilAConstraintJoinsThem) {
  IncrementalOptimizer3 inc;
  const Pose3 start_b =
      Pose3::FromRotationVector(Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(10, 0, 0));
  inc.AddVertex(0, Pose3::Identity());
  inc.AddVertex(100, start_b);
  Constraint3 c;
  c.T_from_to = Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 0, 0));
  for (VertexId base : {0, 100}) {
    for (VertexId k = 0; k < 5; ++k) {
      c.from = base + k;
      c.to = base + k + 1;
      inc.AddVertex(c.to, inc.Pose(c.from) *
                              Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.2, 0.1, 0)));
      inc.AddConstraint(c);
    }
  }
  inc.Update(UpdateMode::kFull);
  // Each robot's first pose is its gauge and stays put; odometry is satisfied exactly.
  EXPECT_LT((inc.Pose(100).translation - start_b.translation).norm(), 1e-12);
  EXPECT_LT((inc.Pose(105).translation - (start_b * Eigen::Vector3d(5, 0, 0))).norm(), 1e-6);
  EXPECT_LT(inc.Objective(), 1e-10);

  // An inter-robot constraint joins the components: only vertex 0 stays the gauge.
  Constraint3 join;
  join.from = 5;
  join.to = 100;
  join.kind = ConstraintKind::kLoop;
  join.T_from_to = Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 3, 0));
  inc.AddConstraint(join);
  const UpdateSummary full = inc.Update(UpdateMode::kFull);
  EXPECT_EQ(full.free_poses, 11u);
  EXPECT_LT((inc.Pose(100).translation - Eigen::Vector3d(5, 3, 0)).norm(), 1e-6);
  EXPECT_LT(inc.Objective(), 1e-10);
}

TEST(IncrementalOptimizer, BadInputIsRejectedAndChangesNothing) {
  IncrementalOptimizer2 inc;
  inc.AddVertex(0, Pose2::Identity());
  inc.AddVertex(1, Pose2(1, 0, 0));
  EXPECT_THROW(inc.AddVertex(1, Pose2::Identity()), InputError);
  EXPECT_THROW(inc.AddVertex(2, Pose2(std::nan(""), 0, 0)), InputError);
  Constraint2 c;
  c.from = 0;
  c.to = 5;
  EXPECT_THROW(inc.AddConstraint(c), InputError);
  c.to = 0;
  EXPECT_THROW(inc.AddConstraint(c), InputError);
  c.to = 1;
  c.information(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(inc.AddConstraint(c), InputError);
  EXPECT_EQ(inc.NumConstraints(), 0u);
  EXPECT_EQ(inc.NumVertices(), 2u);
  EXPECT_THROW(inc.Pose(9), InputError);
  EXPECT_EQ(inc.Update(UpdateMode::kLocal).termination, OptimizationTermination::kNothingToDo);
}

}  // namespace
}  // namespace cairn
