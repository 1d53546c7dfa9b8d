// The integration test: a `cairn node frontend` process and a `cairn node backend`
// process on a synthetic sequence produce the same optimised poses as the in-process `cairn run`.
// Long: about 30 s on 2 cores (40 frames through the frontend twice).

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cairn/graph/trajectory.h"
#include "common/cli_runner.h"
#include "nodes/backend_process.h"

namespace cairn::nodes {
namespace {

namespace fs = std::filesystem;

TEST(PipelineLongProcesses, FrontendAndBackendProcessesMatchTheInProcessRun) {
  const test::TempDir dir;
  const fs::path sequence = dir.path() / "sequence";
  const cairn::test::RunResult synth = cairn::test::RunCairn(
      // The loop in 40 frames: fast motion, so a keyframe every few frames (about 14).
      "synth --trajectory loop --frames 40 --quiet --out " + cairn::test::Quote(sequence.string()),
      dir.path());
  ASSERT_EQ(synth.exit_code, 0) << synth.output;

  // (b) In process, on its own topics (another suffix) of the test's domain.
  const fs::path run_config = dir.path() / "run.json";
  std::ofstream(run_config) << nlohmann::json{
      {"domain", test::TestDomain()},
      {"topic_suffix", test::TopicSuffix() +
                           "_run"}}.dump();
  const fs::path run = dir.path() / "run";
  const cairn::test::RunResult in_process = cairn::test::RunCairn(
      "run --quiet --source tum:" + cairn::test::Quote(sequence.string()) + " --config " +
          cairn::test::Quote(run_config.string()) + " --out " + cairn::test::Quote(run.string()),
      dir.path());
  ASSERT_EQ(in_process.exit_code, 0) << in_process.output;
  const Trajectory expected = ReadTumTrajectory((run / "keyframes.txt").string());
  ASSERT_GE(expected.size(), 5u);

  // (a) Two processes over loopback DDS, sharing one configuration (domain, topic suffix).
  const fs::path config = test::WriteBackendConfig(dir.path(), "backend");
  test::BackendProcess backend(config, dir.path() / "backend.log");
  ASSERT_TRUE(backend.started());
  const cairn::test::RunResult frontend = cairn::test::RunCairn(
      "node frontend --quiet --config " + cairn::test::Quote(config.string()) + " --tum " +
          cairn::test::Quote(sequence.string()),
      dir.path());
  ASSERT_EQ(frontend.exit_code, 0) << frontend.output << backend.Log();

  // The backend's latest poses (transient-local) once they hold every keyframe.
  test::TestBus bus;
  std::optional<dds::OptimizedPosesRecord> latest;
  const auto deadline = std::chrono::steady_clock::now() + test::kTimeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto got = bus.LateJoinerPoses();
    if (!got.empty() && got.back().poses.size() >= expected.size()) {
      latest = got.back();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_TRUE(latest) << backend.Log();
  ASSERT_EQ(latest->poses.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const dds::KeyframePose& p = latest->poses[i];
    EXPECT_EQ(p.key.robot, 0);
    EXPECT_EQ(p.key.keyframe, static_cast<VertexId>(i));
    EXPECT_LT((p.T_world_keyframe.translation - expected[i].T_world_body.translation).norm(), 1e-6)
        << "keyframe " << i;
    EXPECT_LT(p.T_world_keyframe.rotation.angularDistance(expected[i].T_world_body.rotation), 1e-6)
        << "keyframe " << i;
  }
  backend.Signal(SIGTERM);
  EXPECT_EQ(backend.Wait(std::chrono::seconds(30)), 0) << backend.Log();
}

}  // namespace
}  // namespace cairn::nodes
