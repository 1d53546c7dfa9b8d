// Optimised poses are transient-local keep-last 1: a subscriber that joins after the updates
// receives the latest poses at once (and only those), also from a backend restarted on its store
// that has received nothing since.

#include "nodes/backend_process.h"

namespace cairn::nodes {
namespace {

using test::Between;
using test::Keyframe;

TEST(BackendNodeProcess, ALateJoiningSubscriberReceivesTheLatestPoses) {
  const test::TempDir dir;
  const std::filesystem::path store = dir.path() / "graph.db";
  test::TestBus bus;
  const int n = 12;
  GraphService reference(test::ReferenceOptions());
  std::uint64_t sent = 0;
  {
    test::BackendProcess backend(test::WriteBackendConfig(dir.path(), "first", store),
                                 dir.path() / "first.log");
    ASSERT_TRUE(backend.started());
    const auto baseline = bus.Handshake("first");
    ASSERT_TRUE(baseline) << backend.Log();
    test::TestBus::AddProbes(reference, *baseline);
    sent = baseline->received;
    for (int k = 0; k < n; ++k) {
      const KeyframeRecord keyframe = Keyframe(1, k, k + 1, n);
      bus.Send(keyframe), ++sent;
      reference.Submit(keyframe);
      if (k == 0) continue;
      const ConstraintRecord odometry = Between(1, k - 1, k, k, n);
      bus.Send(odometry), ++sent;
      reference.Submit(odometry);
      // One update per keyframe, so that several revisions are published.
      ASSERT_TRUE(bus.WaitForStatus("first", [&](const dds::NodeStatusRecord& s) {
        return test::Acknowledged(s, StreamKind::kConstraints, 1) == k;
      })) << backend.Log();
    }
    const auto status = bus.WaitForStatus(
        "first", [&](const dds::NodeStatusRecord& s) { return s.received == sent; });
    ASSERT_TRUE(status && status->received == sent) << backend.Log();
    reference.Update(UpdateMode::kFull);

    const auto poses = bus.LateJoinerPoses();
    ASSERT_EQ(poses.size(), 1u) << "keep-last 1: only the latest poses";
    EXPECT_GE(poses[0].graph_revision, static_cast<std::uint64_t>(n - 1));
    EXPECT_EQ(poses[0].header.frame_id, dds::kWorldFrameId);
    // An odometry chain: every solve reaches the composition of the measurements.
    test::ExpectSamePoses(reference.Poses(), poses[0], 1e-6);

    backend.Signal(SIGINT);
    EXPECT_EQ(backend.Wait(test::kTimeout), 0) << backend.Log();
    EXPECT_EQ(backend.Log().find("backend ["), std::string::npos) << "a status line in a pipe";
  }
  // Restarted on the store, nothing new sent: the replayed poses are published at start.
  test::BackendProcess restarted(test::WriteBackendConfig(dir.path(), "second", store),
                                 dir.path() / "second.log");
  ASSERT_TRUE(restarted.started());
  // The node publishes the replayed poses and a status at start; its first spin re-optimises the
  // replayed graph (a full update) and publishes those poses before its next status. Waiting for a
  // second status keeps the late joiner from catching both publications (it did, under load).
  int statuses = 0;
  const auto status = bus.WaitForStatus("second", [&](const dds::NodeStatusRecord& s) {
    return test::Acknowledged(s, StreamKind::kKeyframes, 1) == n &&
           test::Acknowledged(s, StreamKind::kConstraints, 1) == n - 1 && ++statuses >= 2;
  });
  ASSERT_TRUE(status) << restarted.Log();
  EXPECT_EQ(status->accepted, 0u);  // the constraints' transient-local history: duplicates
  const auto poses = bus.LateJoinerPoses();
  ASSERT_EQ(poses.size(), 1u);
  test::ExpectSamePoses(reference.Poses(), poses[0], 1e-6);
  restarted.Signal(SIGTERM);
  EXPECT_EQ(restarted.Wait(test::kTimeout), 0) << restarted.Log();
}

}  // namespace
}  // namespace cairn::nodes
