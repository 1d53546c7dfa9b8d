// A `cairn node backend` process fed malformed keyframes and constraints interleaved with valid
// ones: every malformed sample is rejected and counted, duplicates and gaps are counted exactly,
// the node keeps running, and the optimised poses are those of the valid samples alone.

#include <limits>

#include "nodes/backend_process.h"

namespace cairn::nodes {
namespace {

using test::Between;
using test::Keyframe;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(BackendNodeProcess, MalformedSamplesAreRejectedAndCountedWhileValidOnesApply) {
  const test::TempDir dir;
  test::TestBus bus;
  test::BackendProcess backend(test::WriteBackendConfig(dir.path(), "fuzzed"),
                               dir.path() / "backend.log");
  ASSERT_TRUE(backend.started());
  const auto baseline = bus.Handshake("fuzzed");
  ASSERT_TRUE(baseline) << backend.Log();

  const int n = 16;
  const RobotId robot = 0;
  GraphService reference(test::ReferenceOptions());  // the valid samples alone, in process
  test::TestBus::AddProbes(reference, *baseline);
  // Counted from the handshake's status on (its probes are all applied or duplicates).
  std::uint64_t sent = baseline->received, rejected = 0, duplicates = baseline->duplicates,
                gaps = 0;
  ASSERT_EQ(baseline->rejected, 0u);
  ASSERT_EQ(baseline->gaps, 0u);

  // ---- keyframes (stream: robot 0) ----
  SequenceNumber seq = 0;
  SequenceNumber keyframes_acknowledged = 0;  // up to the gap that stays open
  for (int k = 0; k < n; ++k) {
    const KeyframeRecord valid = Keyframe(robot, k, ++seq, n);
    bus.Send(valid), ++sent;
    reference.Submit(valid);
    if (k == 3) {  // NaN position
      auto out = dds::ToIdl(Keyframe(robot, 100, ++seq, n));
      out.msg.pose_world_keyframe.position.y = kNaN;
      bus.SendRaw(out.msg), ++sent, ++rejected;
    } else if (k == 5) {  // non-unit quaternion
      auto out = dds::ToIdl(Keyframe(robot, 101, ++seq, n));
      out.msg.pose_world_keyframe.orientation.w *= 1.5;
      bus.SendRaw(out.msg), ++sent, ++rejected;
    } else if (k == 7) {  // the same sequence number again
      bus.Send(valid), ++sent, ++duplicates;
    } else if (k == 9) {  // one number never sent: a gap that stays open
      keyframes_acknowledged = seq;
      ++seq, ++gaps;
    } else if (k == 11) {  // a cluster of negative extent
      KeyframeRecord bad = Keyframe(robot, 102, ++seq, n);
      bad.clusters.push_back(
          ClusterSummary{1, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(-1, 0, 0), 3});
      bus.Send(bad), ++sent, ++rejected;
    } else if (k == 13) {  // a sequence number beyond int64 (FromIdl refuses it)
      auto out = dds::ToIdl(Keyframe(robot, 103, 1, n));
      out.msg.sequence_number = std::numeric_limits<std::uint64_t>::max();
      bus.SendRaw(out.msg), ++sent, ++rejected;
    }
  }
  // All keyframes handled before the constraints, so that no constraint precedes its keyframes.
  auto status = bus.WaitForStatus(
      "fuzzed", [&](const dds::NodeStatusRecord& s) { return s.received == sent; });
  ASSERT_TRUE(status && status->received == sent)
      << (status ? "received " + std::to_string(status->received) : std::string("no status"))
      << " of " << sent << "\n"
      << backend.Log();

  // ---- constraints (stream: producer 0) ----
  SequenceNumber cseq = 0;
  auto bad_constraint = [&](const std::function<void(dds::msg::Constraint&)>& spoil) {
    auto out = dds::ToIdl(Between(robot, 2, 3, ++cseq, n));
    spoil(out.msg);
    bus.SendRaw(out.msg), ++sent, ++rejected;
  };
  std::vector<ConstraintRecord> valid;
  for (int k = 1; k < n; ++k) valid.push_back(Between(robot, k - 1, k, 0, n));
  valid.push_back(Between(robot, n - 1, 0, 0, n, ConstraintKind::kLoop));
  for (std::size_t i = 0; i < valid.size(); ++i) {
    if (i == 6) {  // two valid constraints out of order: a gap, closed when the late one arrives
      valid[i].sequence = cseq + 2;
      valid[i + 1].sequence = cseq + 1;
      cseq += 2;
      bus.Send(valid[i]), bus.Send(valid[i + 1]), sent += 2, ++gaps;
      reference.Submit(valid[i]), reference.Submit(valid[i + 1]);
      ++i;
      continue;
    }
    valid[i].sequence = ++cseq;
    bus.Send(valid[i]), ++sent;
    reference.Submit(valid[i]);
    switch (i) {
      case 1:
        bad_constraint([](dds::msg::Constraint& m) { m.information[7] = kNaN; });
        break;
      case 2:  // indefinite: a negative eigenvalue
        bad_constraint([](dds::msg::Constraint& m) { m.information[14] = -5.0; });
        break;
      case 3:
        bad_constraint([](dds::msg::Constraint& m) { m.kind = 7; });
        break;
      case 4:  // a prior must name one keyframe at both ends
        bad_constraint([](dds::msg::Constraint& m) {
          m.kind = cairn_msg_dds__Constraint_Constants_KIND_PRIOR;
        });
        break;
      case 5: {  // a well-formed prior: this backend has no unary factors (the service rejects it)
        ConstraintRecord prior = Between(robot, 4, 4, ++cseq, n, ConstraintKind::kPrior);
        prior.T_from_to = test::Truth(robot, 4, n);
        bus.Send(prior), ++sent, ++rejected;
        break;
      }
      case 8: {  // neither end known
        bus.Send(Between(robot, 500, 501, ++cseq, n)), ++sent, ++rejected;
        break;
      }
      case 9:  // an odometry constraint from a keyframe to itself
        bad_constraint([](dds::msg::Constraint& m) { m.to_keyframe_id = m.from_keyframe_id; });
        break;
      case 10: {  // zero information (the service rejects it)
        ConstraintRecord zero = Between(robot, 5, 6, ++cseq, n);
        zero.information.setZero();
        bus.Send(zero), ++sent, ++rejected;
        break;
      }
      case 11:
        bad_constraint([](dds::msg::Constraint& m) { m.pose_from_to.orientation.x += 0.1; });
        break;
      case 12:  // an earlier sample again
        bus.Send(valid[3]), ++sent, ++duplicates;
        break;
      default:
        break;
    }
  }
  bad_constraint(
      [](dds::msg::Constraint& m) { m.pose_from_to.position.z = -kNaN; });  // after the loop

  status = bus.WaitForStatus("fuzzed",
                             [&](const dds::NodeStatusRecord& s) { return s.received == sent; });
  ASSERT_TRUE(status && status->received == sent)
      << (status ? "received " + std::to_string(status->received) : std::string("no status"))
      << " of " << sent << "\n"
      << backend.Log();
  EXPECT_EQ(status->accepted, baseline->accepted + 2 * n);
  EXPECT_EQ(status->rejected, rejected);
  EXPECT_EQ(status->duplicates, duplicates);
  EXPECT_EQ(status->gaps, gaps);
  EXPECT_EQ(status->health, dds::Health::kWarn);
  EXPECT_NE(status->last_error.find("Constraint_.pose_from_to"), std::string::npos)
      << status->last_error;
  EXPECT_EQ(test::Acknowledged(*status, StreamKind::kKeyframes, robot), keyframes_acknowledged);
  EXPECT_EQ(test::Acknowledged(*status, StreamKind::kConstraints, robot), cseq);

  const GraphServiceStatus expected = reference.Status();
  EXPECT_EQ(expected.counters.rejected, 0);
  reference.Update(UpdateMode::kFull);
  const auto poses = bus.LateJoinerPoses();
  ASSERT_EQ(poses.size(), 1u);
  test::ExpectSamePoses(reference.Poses(), poses[0], 1e-6);

  backend.Signal(SIGTERM);
  EXPECT_EQ(backend.Wait(test::kTimeout), 0) << backend.Log();
}

}  // namespace
}  // namespace cairn::nodes
