// `cairn odometry` and `cairn landmarks` end to end on a synthetic sequence made by `cairn synth`.

#include <filesystem>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cairn/evaluation/trajectory_metrics.h"
#include "cairn/graph/g2o_io.h"
#include "cairn/graph/trajectory.h"
#include "common/cli_runner.h"
#include "common/test_data.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;
using evaluation::ComputeAte;
using ::testing::HasSubstr;

class OdometryCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(test::TempDir("odometry_cli"));
    const test::RunResult synth =
        test::RunCairn("synth --out " + test::Quote((*dir_ / "seq").string()) +
                           " --frames 20 --speed 60 --sensor kinect -q",
                       *dir_);
    ASSERT_EQ(synth.exit_code, 0) << synth.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path* dir_;
};
fs::path* OdometryCli::dir_ = nullptr;

// --chain: no optimisation, so the trajectory file holds the poses as given out frame by frame.
TEST_F(OdometryCli, ChainWritesThePosesAsGivenOut) {
  const fs::path& d = *dir_;
  const test::RunResult r =
      test::RunCairn("odometry --chain --tum " + test::Quote((d / "seq").string()) + " -o " +
                         test::Quote((d / "chain.txt").string()) + " --stats-json " +
                         test::Quote((d / "chain.json").string()) + " --frames-json " +
                         test::Quote((d / "chain.jsonl").string()),
                     d);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Trajectory estimate = ReadTumTrajectory((d / "chain.txt").string());
  std::istringstream frames(test::ReadAll(d / "chain.jsonl"));
  std::string line;
  std::size_t index = 0;
  while (std::getline(frames, line)) {
    const nlohmann::json f = nlohmann::json::parse(line);
    ASSERT_LT(index, estimate.size());
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(f["t_world_camera"][k].get<double>(), estimate[index].T_world_body.translation[k],
                  1e-4);
    ++index;
  }
  EXPECT_EQ(index, estimate.size());
  const nlohmann::json stats = nlohmann::json::parse(test::ReadAll(d / "chain.json"));
  EXPECT_FALSE(stats.contains("local_map"));
  EXPECT_FALSE(stats.contains("covisibility"));  // the stage did not run: absent, not 0
  const Trajectory truth = ReadTumTrajectory((d / "seq" / "groundtruth.txt").string());
  EXPECT_LT(ComputeAte(truth, estimate).error.rmse, 0.01);
}

TEST_F(OdometryCli, WritesTrajectoryKeyframesGraphAndStats) {
  const fs::path& d = *dir_;
  const test::RunResult r =
      test::RunCairn("odometry --tum " + test::Quote((d / "seq").string()) + " -o " +
                         test::Quote((d / "est.txt").string()) + " --keyframes-out " +
                         test::Quote((d / "kf.txt").string()) + " --graph-out " +
                         test::Quote((d / "kf.g2o").string()) + " --stats-json " +
                         test::Quote((d / "stats.json").string()) + " --frames-json " +
                         test::Quote((d / "frames.jsonl").string()),
                     d);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Trajectory estimate = ReadTumTrajectory((d / "est.txt").string());
  ASSERT_EQ(estimate.size(), 20u) << "one pose per frame";
  // One JSON line a frame, with the pose given out frame by frame: the trajectory file holds the
  // frames on the keyframes after the final solve, which moves them by millimetres here.
  std::istringstream frames(test::ReadAll(d / "frames.jsonl"));
  std::string line;
  std::size_t index = 0;
  while (std::getline(frames, line)) {
    const nlohmann::json f = nlohmann::json::parse(line);
    ASSERT_LT(index, estimate.size());
    EXPECT_EQ(f["frame"], index);
    EXPECT_NEAR(f["timestamp"].get<double>(), estimate[index].timestamp, 1e-6);
    EXPECT_NEAR(f["t_world_camera"][0].get<double>(), estimate[index].T_world_body.translation.x(),
                5e-3);
    EXPECT_EQ(f["registration"] == "first", index == 0) << line;
    // The covisibility step runs on keyframes whose window holds more than their predecessor.
    if (!f["covisibility"].is_null()) EXPECT_TRUE(f["is_keyframe"].get<bool>()) << line;
    for (const char* key : {"inliers", "keypoint_matches", "degenerate", "refined_by_icp",
                            "refined_by_reprojection", "ms"})
      EXPECT_TRUE(f.contains(key)) << key;
    // Every frame after the first registered by its keypoints: the reprojection refinement ran.
    if (index > 0 && f["registration"] == "keyframe" && !f["used_dsig"].get<bool>())
      EXPECT_TRUE(f["refined_by_reprojection"].get<bool>()) << line;
    ++index;
  }
  EXPECT_EQ(index, 20u);
  const Trajectory truth = ReadTumTrajectory((d / "seq" / "groundtruth.txt").string());
  EXPECT_LT(ComputeAte(truth, estimate).error.rmse, 0.01);

  const nlohmann::json stats = nlohmann::json::parse(test::ReadAll(d / "stats.json"));
  for (const char* key : {"frames", "keyframes", "clusters_per_frame", "matched_clusters",
                          "keypoints_kept", "keypoints_dropped", "fallbacks", "ms_per_frame",
                          "stage_ms_per_frame", "cluster_recall", "keypoint_recall", "local_map"})
    EXPECT_TRUE(stats.contains(key)) << key;
  EXPECT_EQ(stats["local_map"]["unusable_updates"], 0);
  EXPECT_EQ(stats["local_map"]["updates"].get<int>() + 1, stats["keyframes"].get<int>());
  EXPECT_EQ(stats["frames"], 20);
  EXPECT_GT(stats["keypoint_recall"].get<double>(), 0.0);

  const Trajectory keyframes = ReadTumTrajectory((d / "kf.txt").string());
  EXPECT_EQ(keyframes.size(), stats["keyframes"].get<std::size_t>());
  const G2oFile graph = ReadG2o((d / "kf.g2o").string());
  EXPECT_EQ(std::get<PoseGraph3>(graph.graph).NumVertices(), keyframes.size());
  EXPECT_EQ(
      std::get<PoseGraph3>(graph.graph).NumConstraints(),
      keyframes.size() - 1 +
          (stats.contains("covisibility") ? stats["covisibility"]["accepted"].get<std::size_t>()
                                          : 0u));
  // The graph goes straight into the optimiser.
  const test::RunResult opt = test::RunCairn("optimize " + test::Quote((d / "kf.g2o").string()) +
                                                 " -o " + test::Quote((d / "opt.g2o").string()),
                                             d);
  EXPECT_EQ(opt.exit_code, 0) << opt.output;
}

TEST_F(OdometryCli, LandmarksDrawsAPicture) {
  const fs::path& d = *dir_;
  const test::RunResult r =
      test::RunCairn("landmarks --tum " + test::Quote((d / "seq").string()) + " --frame 5 --out " +
                         test::Quote((d / "lm.png").string()),
                     d);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("landmarks (+"));  // landmarks and weak clusters counted apart
  ASSERT_TRUE(fs::exists(d / "lm.png"));
  EXPECT_GT(fs::file_size(d / "lm.png"), 10000u);
  const test::RunResult bad =
      test::RunCairn("landmarks --tum " + test::Quote((d / "seq").string()) +
                         " --frame 500 --out " + test::Quote((d / "x.png").string()),
                     d);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.output, HasSubstr("--frame 500"));
}

TEST_F(OdometryCli, MissingFolderAndBadModeAreClearErrors) {
  const fs::path& d = *dir_;
  const test::RunResult missing = test::RunCairn(
      "odometry --tum /nonexistent/seq -o " + test::Quote((d / "e.txt").string()), d);
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.output, HasSubstr("/nonexistent/seq"));
  const test::RunResult mode =
      test::RunCairn("odometry --tum " + test::Quote((d / "seq").string()) + " -o " +
                         test::Quote((d / "e.txt").string()) + " --mode surf",
                     d);
  EXPECT_NE(mode.exit_code, 0);
  EXPECT_THAT(mode.output, HasSubstr("surf"));
}

}  // namespace
}  // namespace cairn
