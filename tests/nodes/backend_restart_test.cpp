// A backend process with a store, SIGKILLed mid-run after it acknowledged some samples, restarted
// on the same store: it has lost nothing it acknowledged, the producer resends from the
// acknowledged point, and the final poses equal those of an uninterrupted in-process run.

#include <atomic>
#include <map>
#include <thread>

#include "nodes/backend_process.h"

namespace cairn::nodes {
namespace {

using test::Between;
using test::Keyframe;

// Two robots' samples in publication order (each robot: keyframe k, then odometry k-1 -> k; a
// loop back to keyframe 0 at the end).
struct Script {
  std::vector<KeyframeRecord> keyframes;
  std::vector<ConstraintRecord> constraints;
  std::vector<std::pair<bool, std::size_t>> order;  // (is keyframe, index)
};

Script MakeScript(int n) {
  Script s;
  for (int k = 0; k < n; ++k) {
    for (RobotId robot : {0, 1}) {
      s.order.push_back({true, s.keyframes.size()});
      s.keyframes.push_back(Keyframe(robot, k, k + 1, n));
      if (k == 0) continue;
      s.order.push_back({false, s.constraints.size()});
      s.constraints.push_back(Between(robot, k - 1, k, k, n));
    }
  }
  for (RobotId robot : {0, 1}) {
    s.order.push_back({false, s.constraints.size()});
    s.constraints.push_back(Between(robot, n - 1, 0, n, n, ConstraintKind::kLoop));
  }
  return s;
}

SequenceNumber Ack(const dds::NodeStatusRecord& s, bool keyframes, RobotId robot) {
  return test::Acknowledged(s, keyframes ? StreamKind::kKeyframes : StreamKind::kConstraints,
                            robot);
}

TEST(BackendNodeProcess, SigkilledAndRestartedOnItsStoreItLosesNothingAcknowledged) {
  const test::TempDir dir;
  const std::filesystem::path store = dir.path() / "graph.db";
  const int n = 60;
  const Script script = MakeScript(n);
  const std::size_t total = script.order.size();

  GraphService reference(test::ReferenceOptions());  // uninterrupted, in process
  test::TestBus bus;
  auto send = [&](std::size_t j) {
    const auto& [is_keyframe, i] = script.order[j];
    if (is_keyframe) {
      bus.Send(script.keyframes[i]);
    } else {
      bus.Send(script.constraints[i]);
    }
  };

  // ---- first run: a paced producer, killed once a third is acknowledged ----
  std::optional<dds::NodeStatusRecord> before_kill;
  {
    test::BackendProcess first(test::WriteBackendConfig(dir.path(), "first", store),
                               dir.path() / "first.log");
    ASSERT_TRUE(first.started());
    const auto baseline = bus.Handshake("first");
    ASSERT_TRUE(baseline) << first.Log();
    test::TestBus::AddProbes(reference, *baseline);
    for (const auto& [is_keyframe, i] : script.order) {
      if (is_keyframe) {
        reference.Submit(script.keyframes[i]);
      } else {
        reference.Submit(script.constraints[i]);
      }
    }
    reference.Update(UpdateMode::kFull);
    std::atomic<bool> stop_sending{false};
    std::thread producer([&] {
      for (std::size_t j = 0; j < total && !stop_sending; ++j) {
        send(j);
        std::this_thread::sleep_for(std::chrono::milliseconds(3));  // pacing, not a wait
      }
    });
    before_kill = bus.WaitForStatus("first", [&](const dds::NodeStatusRecord& s) {
      return s.accepted >= baseline->accepted + total / 3;
    });
    first.Signal(SIGKILL);
    const int code = first.Wait(test::kTimeout);
    stop_sending = true;
    producer.join();
    ASSERT_TRUE(before_kill && before_kill->accepted >= baseline->accepted + total / 3)
        << first.Log();
    EXPECT_EQ(code, -1 - SIGKILL);
  }
  ASSERT_LT(before_kill->accepted, total) << "killed too late to test anything";
  RecordProperty("accepted_before_kill", std::to_string(before_kill->accepted));

  // ---- second run on the same store ----
  test::BackendProcess second(test::WriteBackendConfig(dir.path(), "second", store),
                              dir.path() / "second.log");
  ASSERT_TRUE(second.started());
  auto replayed = bus.WaitForStatus("second", [](const dds::NodeStatusRecord&) { return true; });
  ASSERT_TRUE(replayed) << second.Log();
  for (bool keyframes : {true, false})
    for (RobotId robot : {0, 1})
      EXPECT_GE(Ack(*replayed, keyframes, robot), Ack(*before_kill, keyframes, robot))
          << "acknowledged before the kill, lost after it (keyframes " << keyframes << ", robot "
          << robot << ")";

  // The producer resends from the acknowledged point of each stream until all is acknowledged
  // (keyframes are volatile: those sent while no backend ran are gone; a resend may also reach
  // the new reader before discovery completes, hence the repetition).
  auto done = [&](const dds::NodeStatusRecord& s) {
    return Ack(s, true, 0) == n && Ack(s, true, 1) == n && Ack(s, false, 0) == n &&
           Ack(s, false, 1) == n;
  };
  std::optional<dds::NodeStatusRecord> status = replayed;
  const auto deadline = std::chrono::steady_clock::now() + test::kTimeout;
  while (!done(*status) && std::chrono::steady_clock::now() < deadline) {
    for (std::size_t j = 0; j < total; ++j) {
      const auto& [is_keyframe, i] = script.order[j];
      const SequenceNumber seq =
          is_keyframe ? script.keyframes[i].sequence : script.constraints[i].sequence;
      const RobotId robot =
          is_keyframe ? script.keyframes[i].robot : script.constraints[i].producer;
      if (seq > Ack(*status, is_keyframe, robot)) send(j);
    }
    if (auto s = bus.WaitForStatus("second", done, std::chrono::seconds(2))) status = s;
  }
  ASSERT_TRUE(done(*status)) << second.Log();
  EXPECT_EQ(status->rejected, 0u) << status->last_error;
  EXPECT_EQ(status->health, dds::Health::kOk) << status->last_error;

  const auto poses = bus.LateJoinerPoses();
  ASSERT_EQ(poses.size(), 1u);
  test::ExpectSamePoses(reference.Poses(), poses[0], 1e-6);
  second.Signal(SIGTERM);
  EXPECT_EQ(second.Wait(test::kTimeout), 0) << second.Log();
}

}  // namespace
}  // namespace cairn::nodes
