// A backend process with a store, SIGKILLed mid-run after it acknowledged some samples, restarted
// on the same store: it has lost nothing it acknowledged, the producer resends from the
// acknowledged point, and the final poses equal those of an uninterrupted in-process run.

#include <atomic>
#include <thread>

#include "nodes/backend_process.h"

namespace cairn::nodes {
namespace {

using test::Ack;
using test::MakeScript;
using test::Script;

TEST(BackendNodeProcess, SigkilledAndRestartedOnItsStoreItLosesNothingAcknowledged) {
  const test::TempDir dir;
  const std::filesystem::path store = dir.path() / "graph.db";
  const int n = 60;
  const Script script = MakeScript(n);
  const std::size_t total = script.order.size();

  GraphService reference(test::ReferenceOptions());  // uninterrupted, in process
  test::TestBus bus;

  // ---- first run: a paced producer, killed once a third is acknowledged ----
  std::optional<dds::NodeStatusRecord> before_kill;
  {
    test::BackendProcess first(test::WriteBackendConfig(dir.path(), "first", store),
                               dir.path() / "first.log");
    ASSERT_TRUE(first.started());
    const auto baseline = bus.Handshake("first");
    ASSERT_TRUE(baseline) << first.Log();
    test::TestBus::AddProbes(reference, *baseline);
    test::SubmitScript(reference, script);
    std::atomic<bool> stop_sending{false};
    std::thread producer([&] {
      for (std::size_t j = 0; j < total && !stop_sending; ++j) {
        test::SendStep(bus, script, j);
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

  // The producer resends from the acknowledged point of each stream until all is acknowledged.
  const dds::NodeStatusRecord status =
      test::ResendUntilAcknowledged(bus, "second", script, n, *replayed);
  ASSERT_TRUE(test::AllAcknowledged(status, n)) << second.Log();
  EXPECT_EQ(status.rejected, 0u) << status.last_error;
  EXPECT_EQ(status.health, dds::Health::kOk) << status.last_error;

  const auto poses = bus.LateJoinerPoses();
  ASSERT_EQ(poses.size(), 1u);
  test::ExpectSamePoses(reference.Poses(), poses[0], 1e-6);
  second.Signal(SIGTERM);
  EXPECT_EQ(second.Wait(test::kTimeout), 0) << second.Log();
}

}  // namespace
}  // namespace cairn::nodes
