// Batch optimisation: exact recovery on noise-free graphs, gauge handling, bad input.

#include <gtest/gtest.h>

#include "cairn/backend/initialization.h"
#include "cairn/backend/optimizer.h"
#include "cairn/datasets/synthetic_graph.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

double MaxPositionError(const PoseGraph3& a, const PoseGraph3& b) {
  double e = 0.0;
  for (const auto& [id, pose] : a.vertices)
    e = std::max(e, (pose.translation - b.vertices.at(id).translation).norm());
  return e;
}
double MaxRotationError(const PoseGraph3& a, const PoseGraph3& b) {
  double e = 0.0;
  for (const auto& [id, pose] : a.vertices)
    e = std::max(e, (pose.inverse() * b.vertices.at(id)).angle());
  return e;
}
double MaxPositionError(const PoseGraph2& a, const PoseGraph2& b) {
  double e = 0.0;
  for (const auto& [id, pose] : a.vertices)
    e = std::max(e, (pose.translation - b.vertices.at(id).translation).norm());
  return e;
}

SyntheticGraph NoiseFree(SyntheticKind kind, std::size_t poses) {
  SyntheticGraphOptions o;
  o.kind = kind;
  o.poses = poses;
  o.noise_translation = 0.0;
  o.noise_rotation = 0.0;
  o.seed = 4;
  return GenerateSyntheticGraph(o);
}

struct Case {
  SyntheticKind kind;
  ObjectiveKind objective;
  Initialization init;
};

class NoiseFreeRecovery : public ::testing::TestWithParam<Case> {};

// A noise-free graph started from a perturbed guess (chordal: from scratch; none/odometry: from
// a corrupted file value) must come back to the ground truth with objective 0.
TEST_P(NoiseFreeRecovery, RecoversGroundTruthWithZeroObjective) {
  const Case c = GetParam();
  SyntheticGraph g = NoiseFree(c.kind, 400);
  OptimizerOptions options;
  options.objective = c.objective;
  options.initialization = c.init;
  if (c.kind == SyntheticKind::kManhattan) {
    auto& noisy = std::get<PoseGraph2>(g.noisy);
    const auto& truth = std::get<PoseGraph2>(g.truth);
    for (auto& [id, pose] : noisy.vertices)
      if (id != 0)
        pose = pose * Pose2(0.05 * std::sin(id), 0.05 * std::cos(id), 0.02 * std::sin(3.0 * id));
    const auto summary = Optimize(noisy, options);
    EXPECT_TRUE(summary.usable);
    EXPECT_LT(summary.final_objective, 1e-12);
    EXPECT_LT(MaxPositionError(noisy, truth), 1e-6);
  } else {
    auto& noisy = std::get<PoseGraph3>(g.noisy);
    const auto& truth = std::get<PoseGraph3>(g.truth);
    for (auto& [id, pose] : noisy.vertices)
      if (id != 0)
        pose = pose * Pose3::FromRotationVector(
                          0.02 * Eigen::Vector3d(std::sin(id), std::cos(id), 0.5),
                          0.05 * Eigen::Vector3d(std::cos(2.0 * id), 0.3, std::sin(id)));
    const auto summary = Optimize(noisy, options);
    EXPECT_TRUE(summary.usable);
    EXPECT_LT(summary.final_objective, 1e-12);
    EXPECT_LT(MaxPositionError(noisy, truth), 1e-6);
    EXPECT_LT(MaxRotationError(noisy, truth), 1e-8);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, NoiseFreeRecovery,
    ::testing::Values(
        Case{SyntheticKind::kSphere, ObjectiveKind::kDefault, Initialization::kChordal},
        Case{SyntheticKind::kSphere, ObjectiveKind::kG2o, Initialization::kOdometry},
        Case{SyntheticKind::kSphere, ObjectiveKind::kSeSync, Initialization::kNone},
        Case{SyntheticKind::kGrid, ObjectiveKind::kDefault, Initialization::kNone},
        Case{SyntheticKind::kGrid, ObjectiveKind::kSeSync, Initialization::kChordal},
        Case{SyntheticKind::kManhattan, ObjectiveKind::kDefault, Initialization::kChordal},
        Case{SyntheticKind::kManhattan, ObjectiveKind::kSeSync, Initialization::kOdometry},
        Case{SyntheticKind::kManhattan, ObjectiveKind::kG2o, Initialization::kNone}));

// Chordal initialisation alone is exact on noise-free data.
TEST(ChordalInitialization, ExactOnNoiseFreeGraphs) {
  SyntheticGraph g3 = NoiseFree(SyntheticKind::kSphere, 900);
  auto& noisy3 = std::get<PoseGraph3>(g3.noisy);
  for (auto& [id, pose] : noisy3.vertices)
    if (id != 0) pose = Pose3::Identity();
  InitializeChordal(noisy3, {0});
  EXPECT_LT(MaxPositionError(noisy3, std::get<PoseGraph3>(g3.truth)), 1e-7);
  EXPECT_LT(MaxRotationError(noisy3, std::get<PoseGraph3>(g3.truth)), 1e-9);

  SyntheticGraph g2 = NoiseFree(SyntheticKind::kManhattan, 900);
  auto& noisy2 = std::get<PoseGraph2>(g2.noisy);
  for (auto& [id, pose] : noisy2.vertices)
    if (id != 0) pose = Pose2::Identity();
  InitializeChordal(noisy2, {0});
  EXPECT_LT(MaxPositionError(noisy2, std::get<PoseGraph2>(g2.truth)), 1e-7);
}

// The gauge: the FIX vertex keeps its value; without one, each connected component keeps its
// smallest-id vertex (two robots' independent graphs in one PoseGraph).
TEST(Gauge, FixedVertexAndOneAnchorPerComponent) {
  SyntheticGraphOptions o;
  o.poses = 200;
  o.seed = 9;
  PoseGraph3 a = std::get<PoseGraph3>(GenerateSyntheticGraph(o).noisy);
  o.seed = 10;
  const PoseGraph3 b = std::get<PoseGraph3>(GenerateSyntheticGraph(o).noisy);
  // Robot 2's graph with ids offset by 1000 and moved away.
  const Pose3 offset =
      Pose3::FromRotationVector(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(50, 0, 0));
  for (const auto& [id, pose] : b.vertices) a.vertices[id + 1000] = offset * pose;
  for (auto c : b.constraints) {
    c.from += 1000;
    c.to += 1000;
    c.robot = 2;
    a.constraints.push_back(c);
  }
  const Pose3 v0 = a.vertices.at(0), v1000 = a.vertices.at(1000);
  EXPECT_EQ(GaugeVertices(a), (std::set<VertexId>{0, 1000}));
  const auto summary = Optimize(a);
  EXPECT_TRUE(summary.usable);
  EXPECT_EQ(summary.fixed_poses, 2u);
  EXPECT_EQ((a.vertices.at(0).translation - v0.translation).norm(), 0.0);
  EXPECT_EQ((a.vertices.at(1000).translation - v1000.translation).norm(), 0.0);

  a.fixed = {57};
  const Pose3 v57 = a.vertices.at(57);
  EXPECT_EQ(GaugeVertices(a), (std::set<VertexId>{57, 1000}));
  Optimize(a);
  EXPECT_EQ((a.vertices.at(57).translation - v57.translation).norm(), 0.0);
}

TEST(OptimizerInput, BadGraphsThrowBeforeChangingAnything) {
  PoseGraph3 g;
  g.vertices[0] = Pose3::Identity();
  g.vertices[1] = Pose3::Identity();
  Constraint3 c;
  c.from = 0;
  c.to = 7;
  g.constraints.push_back(c);
  try {
    Optimize(g);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing vertex"), std::string::npos) << e.what();
  }
  g.constraints[0].to = 1;
  g.constraints[0].T_from_to.translation.x() = std::nan("");
  EXPECT_THROW(Optimize(g), InputError);
  g.constraints[0].T_from_to.translation.x() = 1.0;
  g.constraints[0].information(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Optimize(g), InputError);
  OptimizerOptions bad;
  bad.num_threads = 0;
  g.constraints[0].information.setIdentity();
  EXPECT_THROW(Optimize(g, bad), InputError);
  EXPECT_EQ(g.vertices.at(1).translation.norm(), 0.0);  // untouched
}

TEST(RobustLoss, ParsesAndDownweightsAWrongLoop) {
  EXPECT_EQ(RobustLossFromString("huber:2")->type, RobustLoss::Type::kHuber);
  EXPECT_DOUBLE_EQ(RobustLossFromString("cauchy:0.5")->scale, 0.5);
  EXPECT_FALSE(RobustLossFromString("huber:-1"));
  EXPECT_FALSE(RobustLossFromString("tukey"));

  SyntheticGraphOptions o;
  o.kind = SyntheticKind::kManhattan;
  o.poses = 300;
  o.seed = 2;
  SyntheticGraph g = GenerateSyntheticGraph(o);
  auto& graph = std::get<PoseGraph2>(g.noisy);
  const auto& truth = std::get<PoseGraph2>(g.truth);
  // A gross outlier loop closure between far-apart poses.
  Constraint2 wrong;
  wrong.from = 10;
  wrong.to = 250;
  wrong.kind = ConstraintKind::kLoop;
  wrong.T_from_to = Pose2(0.0, 0.0, 0.0);
  wrong.information = Eigen::Vector3d(400, 400, 1e4).asDiagonal();
  graph.constraints.push_back(wrong);
  PoseGraph2 plain = graph;
  Optimize(plain);
  OptimizerOptions robust;
  robust.loss_by_kind[static_cast<int>(ConstraintKind::kLoop)] = *RobustLossFromString("cauchy:1");
  Optimize(graph, robust);
  EXPECT_LT(MaxPositionError(graph, truth), 0.5 * MaxPositionError(plain, truth));
}

}  // namespace
}  // namespace cairn
