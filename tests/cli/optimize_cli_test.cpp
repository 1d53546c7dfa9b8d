// Runs `cairn optimize` and `cairn graph-demo` (the built binary) end to end on temporary files.

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cairn/backend/objective.h"
#include "cairn/datasets/synthetic_graph.h"
#include "cairn/graph/g2o_io.h"
#include "common/cli_runner.h"
#include "common/test_data.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;
using test::RunCairn;
using ::testing::HasSubstr;

class OptimizeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::TempDir("optimize_cli");
    SyntheticGraphOptions o;
    o.poses = 300;
    o.seed = 3;
    const SyntheticGraph g = GenerateSyntheticGraph(o);
    WriteG2o(Path("in.g2o"), g.noisy);
    WriteG2o(Path("truth.g2o"), g.truth);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(OptimizeCli, WritesTheOptimisedGraphAndTheStatsJson) {
  const auto r = RunCairn("optimize " + Path("in.g2o") + " -o " + Path("out.g2o") +
                              " --stats-json " + Path("stats.json"),
                          dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Quiet in a pipe: no carriage-return progress lines.
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
  std::ifstream in(Path("stats.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"poses", "edges", "objective_kind", "initial_objective", "objective",
                          "iterations", "init_seconds", "solve_seconds", "termination"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["poses"], 300);
  EXPECT_EQ(j["objective_kind"], "default");
  EXPECT_EQ(j["termination"], "convergence");
  EXPECT_LT(j["objective"].get<double>(), j["initial_objective"].get<double>());
  // The written graph has the objective the JSON reports.
  const G2oFile out = ReadG2o(Path("out.g2o"));
  EXPECT_NEAR(EvaluateObjective(std::get<PoseGraph3>(out.graph), ObjectiveKind::kDefault),
              j["objective"].get<double>(), 1e-6 * j["objective"].get<double>());
}

TEST_F(OptimizeCli, SelectsObjectiveAndInitialisation) {
  for (const char* objective : {"g2o", "se-sync"}) {
    const auto r = RunCairn(std::string("optimize ") + Path("in.g2o") + " --objective " +
                                objective + " --init odometry --stats-json " + Path("s.json"),
                            dir_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(Path("s.json"));
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["objective_kind"], objective);
    EXPECT_EQ(j["initialization"], "odometry");
  }
}

TEST_F(OptimizeCli, BadInputNamesTheFileAndLine) {
  {
    std::ofstream bad(Path("bad.g2o"));
    bad << "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
        << "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0\n";
  }
  auto r = RunCairn("optimize " + Path("bad.g2o") + " -o " + Path("o.g2o"), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("bad.g2o:3:"));
  EXPECT_FALSE(fs::exists(Path("o.g2o")));

  r = RunCairn("optimize " + Path("missing.g2o"), dir_);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("missing.g2o"));

  r = RunCairn("optimize " + Path("in.g2o") + " --objective chi2", dir_);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--objective"));

  r = RunCairn("optimize " + Path("in.g2o") + " --loop-loss huber:-2", dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("--loop-loss"));
}

TEST(DemoCli, RunsTheMainJobAndWritesItsReport) {
  const fs::path dir = test::TempDir("demo_cli");
  const auto r = RunCairn("graph-demo --poses 400 --out " + (dir / "run").string(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "run" / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"frames", "keyframes", "ate_rmse", "rpe_trans_rmse", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  // Optimisation must beat dead reckoning by a wide margin on the simulated sphere.
  EXPECT_LT(j["ate_rmse"].get<double>(), 0.25 * j["ate_rmse_dead_reckoning"].get<double>());
  EXPECT_LT(j["ate_rmse"].get<double>(), 0.2);
  test::ExpectSvg(dir / "run" / "trajectory.svg");
  fs::remove_all(dir);
}

// The program's heap settings (services/cli/heap_pages.h) change where memory comes from, never a
// result: with them and with the user's own malloc tuning (which switches them off) the written
// graph is byte for byte the same.
TEST_F(OptimizeCli, HeapSettingsDoNotChangeTheResult) {
  const auto with = RunCairn("optimize " + Path("in.g2o") + " -o " + Path("with.g2o"), dir_);
  ASSERT_EQ(with.exit_code, 0) << with.output;
  const auto without = RunCairn("optimize " + Path("in.g2o") + " -o " + Path("without.g2o"), dir_,
                                "GLIBC_TUNABLES=glibc.malloc.check=0");
  ASSERT_EQ(without.exit_code, 0) << without.output;
  const std::string a = test::ReadAll(Path("with.g2o"));
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, test::ReadAll(Path("without.g2o")));
}

// The program stops OpenBLAS' idle workers at start (linear_algebra_threads.h); more solver
// threads start them again, up to more threads than the machine has, with the same solution.
TEST_F(OptimizeCli, MoreThreadsGiveTheSameObjective) {
  auto objective = [&](int threads) {
    const auto r = RunCairn("optimize " + Path("in.g2o") + " -q --threads " +
                                std::to_string(threads) + " --stats-json " + Path("t.json"),
                            dir_);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(Path("t.json"));
    return nlohmann::json::parse(in)["objective"].get<double>();
  };
  const double one = objective(1);
  for (int threads : {2, 3, 8}) EXPECT_NEAR(objective(threads), one, 1e-9 * one) << threads;
}

// --solver picks the engine, the stats name it; auto takes sparse-lm for a 2D graph and Ceres for
// 3D; both engines reach the same optimum; sparse-lm where it does not apply is a clear error.
TEST_F(OptimizeCli, SolverOptionSelectsTheEngine) {
  SyntheticGraphOptions o;
  o.kind = SyntheticKind::kManhattan;
  o.poses = 400;
  o.seed = 5;
  WriteG2o(Path("in2d.g2o"), GenerateSyntheticGraph(o).noisy);
  auto run = [&](const std::string& input, const std::string& solver) {
    const auto r = RunCairn("optimize " + Path(input) + " -q --solver " + solver +
                                " --stats-json " + Path("solver.json"),
                            dir_);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(Path("solver.json"));
    return nlohmann::json::parse(in);
  };
  const nlohmann::json automatic = run("in2d.g2o", "auto");
  EXPECT_EQ(automatic["solver"], "sparse-lm");
  const nlohmann::json ceres = run("in2d.g2o", "ceres");
  EXPECT_EQ(ceres["solver"], "ceres");
  EXPECT_NEAR(automatic["objective"].get<double>(), ceres["objective"].get<double>(),
              1e-9 * ceres["objective"].get<double>());
  EXPECT_EQ(automatic["iterations"], ceres["iterations"]);
  EXPECT_EQ(run("in.g2o", "auto")["solver"], "ceres");

  const auto r = RunCairn("optimize " + Path("in.g2o") + " -q --solver sparse-lm", dir_);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("sparse-lm"));
  const auto bad = RunCairn("optimize " + Path("in2d.g2o") + " -q --solver newton", dir_);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.output, HasSubstr("--solver"));
}

}  // namespace
}  // namespace cairn
