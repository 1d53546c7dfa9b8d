// Runs the built `cairn` binary (CAIRN_BINARY): `cairn eval ate` and `cairn eval rpe`.

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cairn/graph/trajectory.h"
#include "common/cli_runner.h"
#include "common/test_data.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using test::ExpectSvg;
using test::Quote;
using test::ReadAll;
using test::RunCairn;
using test::RunResult;

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

Trajectory Helix(std::size_t n, double rate, double t0) {
  Trajectory t;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) / rate;
    t.push_back(
        {t0 + s, Pose3::FromRotationVector(
                     Eigen::Vector3d(0.2 * std::sin(s), 0.1 * s, 0.4 * s),
                     Eigen::Vector3d(3.0 * std::cos(0.3 * s), 2.0 * std::sin(0.3 * s), 0.05 * s))});
  }
  return t;
}

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::TempDir("eval_cli");
    gt_ = dir_ / "gt.txt";
    est_ = dir_ / "est.txt";
    const Trajectory gt = Helix(2000, 100.0, 1000.0);
    Trajectory est;
    const Pose3 T =
        Pose3::FromRotationVector(Eigen::Vector3d(0.5, -0.2, 1.0), Eigen::Vector3d(1.0, 2.0, -0.5));
    for (std::size_t k = 0; k < gt.size(); k += 3) {
      est.push_back({gt[k].timestamp + 0.003, T * gt[k].T_world_body});
    }
    WriteTumTrajectory(gt_.string(), gt);
    WriteTumTrajectory(est_.string(), est);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string Files() const {
    return "--gt " + Quote(gt_.string()) + " --est " + Quote(est_.string());
  }

  fs::path dir_, gt_, est_;
};

TEST_F(EvalCli, AteOfRigidlyMovedCopyIsZero) {
  const fs::path json = dir_ / "ate.json", svg = dir_ / "ate.svg";
  const RunResult r = RunCairn(
      "eval ate " + Files() + " --json " + Quote(json.string()) + " --plot " + Quote(svg.string()),
      dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("pairs         667"));
  EXPECT_THAT(r.output, HasSubstr("rmse          0.000000 m"));
  const nlohmann::json j = ReadJson(json);
  for (const char* key : {"pairs", "rmse", "mean", "median", "std", "min", "max"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["pairs"].get<int>(), 667);
  EXPECT_LT(j["rmse"].get<double>(), 1e-9);
  EXPECT_LT(j["max"].get<double>(), 1e-9);
  EXPECT_EQ(j["alignment"]["translation"].size(), 3u);
  EXPECT_EQ(j["gt"].get<std::string>(), gt_.string());
  ExpectSvg(svg);
  EXPECT_THAT(ReadAll(svg), HasSubstr("RMSE 0.0000 m"));
}

TEST_F(EvalCli, RpeOfRigidlyMovedCopyIsZero) {
  const fs::path json = dir_ / "rpe.json", svg = dir_ / "rpe.svg";
  const RunResult r = RunCairn("eval rpe " + Files() + " --delta 0.5 --delta-unit s --json " +
                                   Quote(json.string()) + " --plot " + Quote(svg.string()),
                               dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = ReadJson(json);
  for (const char* key : {"pairs", "trans_rmse", "trans_mean", "trans_median", "trans_max",
                          "rot_rmse_deg", "rot_mean_deg", "rot_median_deg", "rot_max_deg"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["pairs"].get<int>(), 600);
  EXPECT_LT(j["trans_rmse"].get<double>(), 1e-6);  // 3 ms stamp shift at 100 Hz ground truth
  EXPECT_EQ(j["delta_unit"].get<std::string>(), "s");
  ExpectSvg(svg);

  const RunResult frames = RunCairn("eval rpe " + Files() + " --delta 10 --delta-unit f", dir_);
  EXPECT_EQ(frames.exit_code, 0) << frames.output;
}

TEST_F(EvalCli, ScaleAndOffsetOptions) {
  // Estimate at half scale and 50 s later: --scale 2 --offset -50 recovers a zero ATE.
  Trajectory est = ReadTumTrajectory(est_.string());
  for (StampedPose& p : est) {
    p.timestamp += 50.0;
    p.T_world_body.translation *= 0.5;
  }
  const fs::path moved = dir_ / "moved.txt", json = dir_ / "moved.json";
  WriteTumTrajectory(moved.string(), est);
  const RunResult r =
      RunCairn("eval ate --gt " + Quote(gt_.string()) + " --est " + Quote(moved.string()) +
                   " --scale 2 --offset -50 --max-difference 0.01 --json " + Quote(json.string()),
               dir_);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadJson(json)["pairs"].get<int>(), 667);
  EXPECT_LT(ReadJson(json)["rmse"].get<double>(), 1e-9);
  const RunResult no_offset =
      RunCairn("eval ate --gt " + Quote(gt_.string()) + " --est " + Quote(moved.string()), dir_);
  EXPECT_NE(no_offset.exit_code, 0);
  EXPECT_THAT(no_offset.output, HasSubstr("timestamp pair"));
}

TEST_F(EvalCli, ErrorsNameThePathAndLine) {
  const fs::path missing = dir_ / "missing.txt";
  RunResult r =
      RunCairn("eval ate --gt " + Quote(missing.string()) + " --est " + Quote(est_.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("cairn: error: "));
  EXPECT_THAT(r.output, HasSubstr(missing.string()));

  const fs::path bad = dir_ / "bad.txt";
  {
    std::ofstream f(bad);
    f << "# header\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 x 1\n";
  }
  r = RunCairn("eval rpe --gt " + Quote(gt_.string()) + " --est " + Quote(bad.string()), dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(bad.string() + ":3: "));
  EXPECT_THAT(r.output, HasSubstr("(qz) is not a number"));

  r = RunCairn("eval ate --gt " + Quote(gt_.string()), dir_);  // --est missing: CLI11 error
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("--est"));

  r = RunCairn("eval rpe " + Files() + " --delta-unit km", dir_);
  EXPECT_NE(r.exit_code, 0);
}

TEST(EvalCliShared, OrbSlamFr2Desk) {
  const std::string gt_rel =
      "rgbd/trajectories/groundtruth/rgbd_dataset_freiburg2_desk-groundtruth.txt";
  const std::string est_rel = "rgbd/trajectories/orbslam_estimate_fr2_desk/fr2_desk_ORB.txt";
  CAIRN_REQUIRE_SHARED(gt_rel);
  CAIRN_REQUIRE_SHARED(est_rel);
  const fs::path dir = test::TempDir("eval_cli_shared");
  const std::string files = "--gt " + Quote(test::SharedFile(gt_rel).string()) + " --est " +
                            Quote(test::SharedFile(est_rel).string());
  const fs::path ate_json = dir / "ate.json", rpe_json = dir / "rpe.json";
  const fs::path ate_svg = dir / "ate.svg", rpe_svg = dir / "rpe.svg";

  RunResult r = RunCairn("eval ate " + files + " --json " + Quote(ate_json.string()) + " --plot " +
                             Quote(ate_svg.string()),
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("rmse          0.008144 m"));
  EXPECT_THAT(r.output, HasSubstr("1 repeated timestamp(s), first at line 10863"));
  const nlohmann::json ate = ReadJson(ate_json);
  EXPECT_EQ(ate["pairs"].get<int>(), 2223);
  EXPECT_NEAR(ate["rmse"].get<double>(), 0.008144, 1e-6);
  EXPECT_NEAR(ate["mean"].get<double>(), 0.007514, 1e-6);
  EXPECT_NEAR(ate["median"].get<double>(), 0.007432, 1e-6);
  EXPECT_NEAR(ate["std"].get<double>(), 0.003140, 1e-6);
  EXPECT_NEAR(ate["min"].get<double>(), 0.000332, 1e-6);
  EXPECT_NEAR(ate["max"].get<double>(), 0.024329, 1e-6);
  ExpectSvg(ate_svg);

  r = RunCairn("eval rpe " + files + " --delta 1 --delta-unit s --json " +
                   Quote(rpe_json.string()) + " --plot " + Quote(rpe_svg.string()),
               dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json rpe = ReadJson(rpe_json);
  EXPECT_EQ(rpe["pairs"].get<int>(), 1998);
  EXPECT_NEAR(rpe["trans_rmse"].get<double>(), 0.007161, 1e-6);
  EXPECT_NEAR(rpe["trans_mean"].get<double>(), 0.006502, 1e-6);
  EXPECT_NEAR(rpe["rot_rmse_deg"].get<double>(), 0.4550, 1e-4);
  EXPECT_NEAR(rpe["rot_mean_deg"].get<double>(), 0.4016, 1e-4);
  ExpectSvg(rpe_svg);

  // Strict reading rejects the repeated ground-truth timestamp, naming the line.
  r = RunCairn("eval ate " + files + " --duplicate-stamps error", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("-groundtruth.txt:10863: duplicated timestamp"));
}

}  // namespace
}  // namespace cairn
