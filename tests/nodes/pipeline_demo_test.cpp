// `cairn demo` end to end on a shortened loop (the full demo is run by hand: README). Long: about
// 30 s on 2 cores (it renders the sequence and runs both nodes over DDS).

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cairn/graph/ply_io.h"
#include "cairn/graph/trajectory.h"
#include "common/cli_runner.h"
#include "common/test_data.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;

TEST(PipelineLongDemo, WritesTheWholeRunFolderWithAnAccurateTrajectory) {
  const fs::path dir = test::TempDir("pipeline_demo");
  const fs::path out = dir / "demo";
  // 120 frames: the lap at twice the default speed, still tracked (ATE about 5 cm; the default
  // 240-frame demo about 6 cm).
  const test::RunResult r =
      test::RunCairn("demo --frames 120 --domain 47 --out " + test::Quote(out.string()), dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("demo: 120 frames"));
  for (const char* file :
       {"trajectory.txt", "keyframes.txt", "groundtruth.txt", "graph.g2o", "map.ply", "stats.json",
        "summary.json", "report.html", "report.md", "input/rgb.txt"})
    EXPECT_TRUE(fs::exists(out / file)) << file;

  std::ifstream is(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(is);
  EXPECT_EQ(summary.at("frames").get<int>(), 120);
  const int keyframes = summary.at("keyframes").get<int>();
  EXPECT_GE(keyframes, 3);
  const double ate = summary.at("ate_rmse").get<double>();
  EXPECT_TRUE(std::isfinite(ate));
  EXPECT_LT(ate, 0.15);  // m, over a 14 m lap without loop closure
  EXPECT_TRUE(std::isfinite(summary.at("rpe_trans_rmse").get<double>()));
  EXPECT_GT(summary.at("seconds").get<double>(), 0);
  EXPECT_TRUE(summary.at("acknowledged").get<bool>());
  EXPECT_EQ(summary.at("backend").at("rejected").get<int>(), 0);

  EXPECT_EQ(ReadTumTrajectory((out / "trajectory.txt").string()).size(), 120u);
  EXPECT_EQ(ReadTumTrajectory((out / "keyframes.txt").string()).size(),
            static_cast<std::size_t>(keyframes));
  const ColouredCloud map = ReadPly((out / "map.ply").string());
  EXPECT_GT(map.size(), 10000u);
  EXPECT_EQ(map.size(), summary.at("map_points").get<std::size_t>());
  EXPECT_THAT(test::ReadAll(out / "report.html"), ::testing::HasSubstr("<svg"));
}

}  // namespace
}  // namespace cairn
