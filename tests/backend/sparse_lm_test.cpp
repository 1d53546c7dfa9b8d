// The sparse Levenberg-Marquardt engine for 2D graphs (backend/src/sparse_lm_2d.h): it reaches the
// Ceres engine's optimum (objective to 1e-9 relative, poses to 1e-6) with the same iterations and
// termination, recovers the ground truth of noise-free graphs, and is what `auto` picks for 2D
// graphs under the default and g2o objectives without robust losses.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <ceres/solver.h>

#include "backend/src/sparse_lm_2d.h"
#include "cairn/backend/optimizer.h"
#include "cairn/datasets/synthetic_graph.h"
#include "cairn/graph/error.h"
#include "cairn/graph/g2o_io.h"
#include "common/test_data.h"

namespace cairn {
namespace {

double MaxPositionError(const PoseGraph2& a, const PoseGraph2& b) {
  double e = 0.0;
  for (const auto& [id, pose] : a.vertices)
    e = std::max(e, (pose.translation - b.vertices.at(id).translation).norm());
  return e;
}
double MaxAngleError(const PoseGraph2& a, const PoseGraph2& b) {
  double e = 0.0;
  for (const auto& [id, pose] : a.vertices)
    e = std::max(e, std::abs(WrapAngle(pose.theta - b.vertices.at(id).theta)));
  return e;
}

// A rows x cols lattice (1 m apart, headings varying), odometry along a serpentine, loop edges to
// the lattice neighbour in the previous row. Measurements from the truth with Gaussian noise
// (std-dev `noise` m and noise / 10 rad); information non-diagonal (a random SPD matrix per edge).
struct Planar {
  PoseGraph2 noisy, truth;
};
Planar PlanarGrid(int rows, int cols, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Planar g;
  auto id = [&](int r, int c) {
    return static_cast<VertexId>(r * cols + (r % 2 ? cols - 1 - c : c));
  };
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      g.truth.vertices[id(r, c)] = Pose2(c, r, 0.3 * std::sin(0.7 * r + 1.3 * c));
  auto add = [&](VertexId a, VertexId b, ConstraintKind kind) {
    Constraint2 e;
    e.from = a;
    e.to = b;
    e.kind = kind;
    const Pose2 exact = g.truth.vertices.at(a).inverse() * g.truth.vertices.at(b);
    e.T_from_to =
        exact * Pose2(noise * normal(rng), noise * normal(rng), 0.1 * noise * normal(rng));
    Eigen::Matrix3d A = Eigen::Matrix3d::Random() * 0.5 + Eigen::Matrix3d::Identity();
    e.information = A * A.transpose() * 100.0;
    g.truth.constraints.push_back(e);
  };
  const VertexId n = static_cast<VertexId>(rows * cols);
  for (VertexId v = 1; v < n; ++v) add(v - 1, v, ConstraintKind::kOdometry);
  for (int r = 1; r < rows; ++r)
    for (int c = 0; c < cols; ++c) add(id(r - 1, c), id(r, c), ConstraintKind::kLoop);
  g.noisy = g.truth;
  g.noisy.constraints = g.truth.constraints;
  // Dead reckoning from the noisy odometry as the vertex values.
  for (VertexId v = 1; v < n; ++v)
    g.noisy.vertices[v] = g.noisy.vertices.at(v - 1) * g.noisy.constraints[v - 1].T_from_to;
  if (noise == 0.0) g.noisy.vertices = g.truth.vertices;
  return g;
}

// Edges written i > j (measurement inverted, information moved to the other frame), repeated
// edges, and non-diagonal information: the same objective written differently.
void MakeAwkward(PoseGraph2& graph) {
  std::mt19937 rng(11);
  const std::size_t original = graph.constraints.size();
  for (std::size_t k = 0; k < original; ++k) {
    Constraint2& e = graph.constraints[k];
    if (k % 3 == 0) {
      Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
      A(0, 1) = 0.3;
      A(2, 0) = -0.2;
      e.information = A.transpose() * e.information * A;
    }
    if (k % 5 == 0) graph.constraints.push_back(e);  // repeated
    if (k % 4 == 1) {
      // Reverse: T_j_i = T_i_j^-1; the error of the reversed edge is not the same function, but it
      // is a valid edge with the ends swapped.
      std::swap(e.from, e.to);
      e.T_from_to = e.T_from_to.inverse();
    }
  }
}

struct EngineRun {
  OptimizationSummary summary;
  PoseGraph2 graph;
  std::vector<IterationReport> reports;
};
EngineRun Solve(PoseGraph2 graph, OptimizerOptions options, SolverEngine engine) {
  EngineRun run;
  options.solver = engine;
  options.on_iteration = [&run](const IterationReport& r) { run.reports.push_back(r); };
  run.summary = Optimize(graph, options);
  run.graph = std::move(graph);
  return run;
}

// The two engines on one graph: same start, same optimum, same path.
void ExpectSameAsCeres(const PoseGraph2& graph, const OptimizerOptions& options,
                       const std::string& what) {
  SCOPED_TRACE(what);
  const EngineRun ceres = Solve(graph, options, SolverEngine::kCeres);
  const EngineRun sparse = Solve(graph, options, SolverEngine::kSparseLm);
  EXPECT_EQ(ceres.summary.solver, SolverEngine::kCeres);
  EXPECT_EQ(sparse.summary.solver, SolverEngine::kSparseLm);
  EXPECT_DOUBLE_EQ(sparse.summary.input_objective, ceres.summary.input_objective);
  EXPECT_DOUBLE_EQ(sparse.summary.initial_objective, ceres.summary.initial_objective);
  EXPECT_NEAR(sparse.summary.final_objective, ceres.summary.final_objective,
              1e-9 * ceres.summary.final_objective + 1e-15);
  EXPECT_LT(MaxPositionError(sparse.graph, ceres.graph), 1e-6);
  EXPECT_LT(MaxAngleError(sparse.graph, ceres.graph), 1e-6);
  EXPECT_EQ(sparse.summary.iterations, ceres.summary.iterations);
  EXPECT_EQ(sparse.summary.termination, ceres.summary.termination);
  EXPECT_EQ(sparse.summary.usable, ceres.summary.usable);
  EXPECT_EQ(sparse.summary.fixed_poses, ceres.summary.fixed_poses);
  EXPECT_EQ(sparse.summary.information_repaired, ceres.summary.information_repaired);
  // The first word of Ceres' message ("Function", "Parameter", "Gradient", "Maximum").
  EXPECT_EQ(sparse.summary.message.substr(0, sparse.summary.message.find(' ')),
            ceres.summary.message.substr(0, ceres.summary.message.find(' ')))
      << sparse.summary.message << " / " << ceres.summary.message;
  // The progress callback sees the same iterations. Intermediate iterates agree less closely than
  // the optimum on ill-conditioned files: input_INTEL starts at an objective of 2.2e7 (gradient
  // 7e9), and its first Gauss-Newton step lands at 1283.257 with Ceres' factorisation and 1283.259
  // with the block one (2e-6 relative; the rounding of two factorisations amplified by the
  // conditioning); both then reach the same optimum. Hence 1e-5 here.
  ASSERT_EQ(sparse.reports.size(), ceres.reports.size());
  for (std::size_t k = 0; k < sparse.reports.size(); ++k) {
    EXPECT_EQ(sparse.reports[k].iteration, ceres.reports[k].iteration);
    EXPECT_NEAR(sparse.reports[k].objective, ceres.reports[k].objective,
                1e-5 * ceres.reports[k].objective);
  }
}

PoseGraph2 Manhattan(std::size_t poses, unsigned seed) {
  SyntheticGraphOptions o;
  o.kind = SyntheticKind::kManhattan;
  o.poses = poses;
  o.seed = seed;
  return std::get<PoseGraph2>(GenerateSyntheticGraph(o).noisy);
}

TEST(SparseLm, SameOptimumAsCeresOnSyntheticGraphs) {
  for (const Initialization init :
       {Initialization::kChordal, Initialization::kOdometry, Initialization::kNone}) {
    OptimizerOptions options;
    options.initialization = init;
    const std::string name = ToString(init);
    ExpectSameAsCeres(Manhattan(1500, 3), options, "manhattan, init " + name);
    ExpectSameAsCeres(PlanarGrid(20, 25, 0.05, 5).noisy, options, "planar grid, init " + name);
    PoseGraph2 awkward = Manhattan(800, 7);
    MakeAwkward(awkward);
    ExpectSameAsCeres(awkward, options, "manhattan, reversed/repeated edges, init " + name);
    options.objective = ObjectiveKind::kG2o;  // = default in 2D
    ExpectSameAsCeres(PlanarGrid(12, 12, 0.1, 6).noisy, options, "planar grid, g2o, init " + name);
  }
}

TEST(SparseLm, SameOptimumAsCeresWithFixedVerticesAndSeveralComponents) {
  OptimizerOptions options;
  PoseGraph2 g = Manhattan(600, 8);
  g.fixed = {42};
  ExpectSameAsCeres(g, options, "one FIX vertex");
  // Two FIX vertices joined by a constraint (a constant residual, which Ceres drops from the
  // minimisation but counts in the objective).
  g.fixed = {0, 1, 300};
  ExpectSameAsCeres(g, options, "FIX vertices joined by an edge");
  // A second robot's graph: one gauge vertex per component.
  PoseGraph2 b = Manhattan(300, 9);
  for (const auto& [id, pose] : b.vertices) g.vertices[id + 5000] = Pose2(40, 0, 1.0) * pose;
  for (auto c : b.constraints) {
    c.from += 5000;
    c.to += 5000;
    g.constraints.push_back(c);
  }
  g.fixed.clear();
  ExpectSameAsCeres(g, options, "two components, non-contiguous ids");
  options.initialization = Initialization::kNone;
  g.fixed = {5100};
  ExpectSameAsCeres(g, options, "two components, FIX in the second");
}

TEST(SparseLm, RecoversTheGroundTruthOfNoiseFreeGraphs) {
  for (const bool manhattan : {true, false}) {
    PoseGraph2 noisy, truth;
    if (manhattan) {
      SyntheticGraphOptions o;
      o.kind = SyntheticKind::kManhattan;
      o.poses = 700;
      o.noise_translation = 0.0;
      o.noise_rotation = 0.0;
      const SyntheticGraph g = GenerateSyntheticGraph(o);
      noisy = std::get<PoseGraph2>(g.noisy);
      truth = std::get<PoseGraph2>(g.truth);
    } else {
      const Planar g = PlanarGrid(15, 15, 0.0, 2);
      noisy = g.noisy;
      truth = g.truth;
    }
    for (auto& [id, pose] : noisy.vertices)
      if (id != 0)
        pose = pose * Pose2(0.1 * std::sin(id), 0.1 * std::cos(id), 0.05 * std::sin(3.0 * id));
    OptimizerOptions options;
    options.initialization = Initialization::kNone;
    options.solver = SolverEngine::kSparseLm;
    const OptimizationSummary summary = Optimize(noisy, options);
    EXPECT_TRUE(summary.usable) << summary.message;
    EXPECT_EQ(summary.solver, SolverEngine::kSparseLm);
    EXPECT_GT(summary.initial_objective, 1.0);
    EXPECT_LT(summary.final_objective, 1e-12);
    EXPECT_LT(MaxPositionError(noisy, truth), 1e-6);
    EXPECT_LT(MaxAngleError(noisy, truth), 1e-8);
  }
}

TEST(SparseLm, TerminationReasonsMatchCeres) {
  const PoseGraph2 g = Manhattan(500, 4);
  OptimizerOptions options;
  options.initialization = Initialization::kOdometry;
  options.max_iterations = 0;
  ExpectSameAsCeres(g, options, "max_iterations 0");
  options.max_iterations = 1;
  ExpectSameAsCeres(g, options, "max_iterations 1");
  {
    const EngineRun r = Solve(g, options, SolverEngine::kSparseLm);
    EXPECT_EQ(r.summary.termination, OptimizationTermination::kNoConvergence);
    EXPECT_TRUE(r.summary.usable);
    EXPECT_EQ(r.summary.iterations, 1);
  }
  options.max_iterations = 500;
  options.parameter_tolerance = 1.0;  // every step is "small"
  ExpectSameAsCeres(g, options, "parameter tolerance");
  options.parameter_tolerance = 1e-10;
  options.function_tolerance = 0.0;
  options.gradient_tolerance = 1e-3;
  ExpectSameAsCeres(g, options, "gradient tolerance");
  {
    const EngineRun r = Solve(g, options, SolverEngine::kSparseLm);
    EXPECT_EQ(r.summary.termination, OptimizationTermination::kConvergence);
    EXPECT_EQ(r.summary.message.rfind("Gradient tolerance reached", 0), 0u) << r.summary.message;
    EXPECT_LE(r.reports.back().gradient_max_norm, 1e-3);
  }
  options = OptimizerOptions{};
  const EngineRun r = Solve(g, options, SolverEngine::kSparseLm);
  EXPECT_EQ(r.summary.message.rfind("Function tolerance reached", 0), 0u) << r.summary.message;
  // A small initial trust region: rejected steps (radius shrinks) along the way.
  options.initialization = Initialization::kOdometry;
  options.initial_trust_region_radius = 1e-3;
  ExpectSameAsCeres(g, options, "small initial trust region");
}

TEST(SparseLm, EmptyAndFullyFixedGraphs) {
  PoseGraph2 g;
  g.vertices[0] = Pose2(1, 2, 0.5);
  g.vertices[1] = Pose2(2, 2, 0.5);
  OptimizerOptions options;
  options.solver = SolverEngine::kSparseLm;
  OptimizationSummary s = Optimize(g, options);
  EXPECT_TRUE(s.usable);
  EXPECT_EQ(s.termination, OptimizationTermination::kConvergence);
  Constraint2 c;
  c.from = 0;
  c.to = 1;
  c.T_from_to = Pose2(1.5, 0, 0);
  g.constraints.push_back(c);
  g.fixed = {0, 1};
  s = Optimize(g, options);
  EXPECT_TRUE(s.usable);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_GT(s.final_objective, 0.5);  // the constant residual still counts
  EXPECT_DOUBLE_EQ(s.final_objective, EvaluateObjective(g, ObjectiveKind::kDefault));
  EXPECT_EQ(g.vertices.at(1).translation.x(), 2.0);
}

TEST(SolverEngine, AutoPicksSparseLmFor2dDefaultAndG2oWithoutRobustLoss) {
  OptimizerOptions o;
  EXPECT_EQ(ResolveSolverEngine(2, o), SolverEngine::kSparseLm);
  o.objective = ObjectiveKind::kG2o;
  EXPECT_EQ(ResolveSolverEngine(2, o), SolverEngine::kSparseLm);
  EXPECT_EQ(ResolveSolverEngine(3, o), SolverEngine::kCeres);
  o.objective = ObjectiveKind::kSeSync;
  EXPECT_EQ(ResolveSolverEngine(2, o), SolverEngine::kCeres);
  o.objective = ObjectiveKind::kDefault;
  o.loss_by_kind[static_cast<int>(ConstraintKind::kLoop)] = *RobustLossFromString("huber:1");
  EXPECT_EQ(ResolveSolverEngine(2, o), SolverEngine::kCeres);
  o = OptimizerOptions{};
  o.solver = SolverEngine::kCeres;
  EXPECT_EQ(ResolveSolverEngine(2, o), SolverEngine::kCeres);

  for (const char* name : {"auto", "ceres", "sparse-lm"})
    EXPECT_STREQ(ToString(*SolverEngineFromString(name)), name);
  EXPECT_FALSE(SolverEngineFromString("gauss-newton"));

  // What ran is in the summary.
  PoseGraph2 g2 = Manhattan(200, 1);
  EXPECT_EQ(Optimize(g2).solver, SolverEngine::kSparseLm);
  o.solver = SolverEngine::kAuto;
  o.objective = ObjectiveKind::kSeSync;
  EXPECT_EQ(Optimize(g2, o).solver, SolverEngine::kCeres);
  SyntheticGraphOptions s3;
  s3.poses = 100;
  PoseGraph3 g3 = std::get<PoseGraph3>(GenerateSyntheticGraph(s3).noisy);
  EXPECT_EQ(Optimize(g3).solver, SolverEngine::kCeres);

  // Asked for where it does not apply: a clear error, nothing changed.
  o = OptimizerOptions{};
  o.solver = SolverEngine::kSparseLm;
  const Pose3 before = g3.vertices.at(5);
  EXPECT_THROW(Optimize(g3, o), InputError);
  EXPECT_EQ((g3.vertices.at(5).translation - before.translation).norm(), 0.0);
  o.objective = ObjectiveKind::kSeSync;
  try {
    Optimize(g2, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sparse-lm"), std::string::npos) << e.what();
  }
}

TEST(SparseLm, BadInputGivesTheSameErrors) {
  PoseGraph2 g;
  g.vertices[0] = Pose2();
  g.vertices[1] = Pose2();
  Constraint2 c;
  c.from = 0;
  c.to = 7;
  g.constraints.push_back(c);
  for (const SolverEngine engine : {SolverEngine::kCeres, SolverEngine::kSparseLm}) {
    OptimizerOptions o;
    o.solver = engine;
    try {
      Optimize(g, o);
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("missing vertex"), std::string::npos) << e.what();
    }
  }
  g.constraints[0].to = 1;
  g.constraints[0].information(1, 1) = std::nan("");
  OptimizerOptions o;
  o.solver = SolverEngine::kSparseLm;
  EXPECT_THROW(Optimize(g, o), InputError);
}

// Ceres' defaults the engine copies.
TEST(SparseLm, ConstantsAreCeresDefaults) {
  const ceres::Solver::Options ceres;
  const internal::SparseLmOptions lm;
  EXPECT_EQ(lm.max_trust_region_radius, ceres.max_trust_region_radius);
  EXPECT_EQ(lm.min_trust_region_radius, ceres.min_trust_region_radius);
  EXPECT_EQ(lm.min_lm_diagonal, ceres.min_lm_diagonal);
  EXPECT_EQ(lm.max_lm_diagonal, ceres.max_lm_diagonal);
  EXPECT_EQ(lm.min_relative_decrease, ceres.min_relative_decrease);
  EXPECT_EQ(lm.max_consecutive_invalid_steps, ceres.max_num_consecutive_invalid_steps);
  EXPECT_FALSE(ceres.use_nonmonotonic_steps);
}

// The shared 2D benchmark files (skipped when ../shared/datasets is absent).
class SharedFile2d : public ::testing::TestWithParam<const char*> {};

TEST_P(SharedFile2d, SameOptimumAsCeres) {
  const std::string relative = std::string("posegraph/2d/") + GetParam();
  CAIRN_REQUIRE_SHARED(relative);
  G2oFile file = ReadG2o(test::SharedFile(relative).string());
  ExpectSameAsCeres(std::get<PoseGraph2>(file.graph), OptimizerOptions{}, relative);
}

INSTANTIATE_TEST_SUITE_P(Benchmarks, SharedFile2d,
                         ::testing::Values("intel.g2o", "input_M3500_g2o.g2o",
                                           "input_INTEL_g2o.g2o", "input_MITb_g2o.g2o", "CSAIL.g2o",
                                           "manhattan.g2o"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           std::string name = param.param;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace cairn
