// The backend service core (graph_service.h): validation, sequence numbers, vertex creation,
// several robots, and restart from the durable store.
#include "cairn/store/graph_service.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

namespace cairn {
namespace {

// Ground truth: keyframe k of robot r on a circle of radius 2 m, robots offset by 10 m.
Pose3 Truth(RobotId robot, VertexId k, int n) {
  const double a = 2.0 * M_PI * static_cast<double>(k) / n;
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())),
               Eigen::Vector3d(10.0 * robot + 2.0 * std::cos(a), 2.0 * std::sin(a), 0.1 * k));
}

KeyframeRecord Keyframe(RobotId robot, VertexId k, SequenceNumber seq, const Pose3& estimate) {
  KeyframeRecord r;
  r.robot = robot;
  r.keyframe = k;
  r.sequence = seq;
  r.stamp = 0.1 * k;
  r.T_world_keyframe = estimate;
  return r;
}

ConstraintRecord Between(RobotId robot, VertexId a, VertexId b, SequenceNumber seq, int n,
                         ConstraintKind kind = ConstraintKind::kOdometry) {
  ConstraintRecord c;
  c.from = {robot, a};
  c.to = {robot, b};
  c.producer = robot;
  c.kind = kind;
  c.T_from_to = Truth(robot, a, n).inverse() * Truth(robot, b, n);
  c.information = 100.0 * Eigen::Matrix<double, 6, 6>::Identity();
  c.sequence = seq;
  return c;
}

// A perturbed estimate, as a frontend's drifting odometry would announce it.
Pose3 Drifted(RobotId robot, VertexId k, int n) {
  Pose3 p = Truth(robot, k, n);
  p.translation += Eigen::Vector3d(0.01 * k, -0.02 * k, 0.005 * k);
  p.rotation =
      p.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * k, Eigen::Vector3d::UnitX()));
  return p;
}

// Feeds robot `robot`'s loop of n keyframes: keyframes, odometry, and a loop n-1 -> 0.
void FeedLoop(GraphService& service, RobotId robot, int n) {
  SequenceNumber constraint_seq = 0;
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(service.Submit(Keyframe(robot, k, k + 1, Drifted(robot, k, n))).verdict,
              SampleVerdict::kApplied);
    if (k > 0) {
      ASSERT_EQ(service.Submit(Between(robot, k - 1, k, ++constraint_seq, n)).verdict,
                SampleVerdict::kApplied);
    }
  }
  ASSERT_EQ(
      service.Submit(Between(robot, n - 1, 0, ++constraint_seq, n, ConstraintKind::kLoop)).verdict,
      SampleVerdict::kApplied);
}

double MaxPositionError(const OptimizedPoses& poses, int n) {
  double worst = 0.0;
  for (const OptimizedPose& p : poses.poses)
    worst = std::max(
        worst, (p.T_world_keyframe.translation - Truth(p.robot, p.keyframe, n).translation).norm());
  return worst;
}

TEST(GraphServiceTest, NoiseFreeLoopsOfSeveralRobotsRecoverTheTruth) {
  GraphService service;
  const int n = 24;
  for (RobotId robot : {0, 1, 2}) FeedLoop(service, robot, n);
  EXPECT_EQ(service.SuggestedUpdateMode(), UpdateMode::kFull);  // loops arrived
  const UpdateSummary summary = service.Update();
  EXPECT_TRUE(summary.usable);
  const OptimizedPoses poses = service.Poses();
  EXPECT_EQ(poses.poses.size(), 3u * n);
  EXPECT_EQ(poses.revision, 1);
  // Each robot's first keyframe holds its gauge (at the truth, drift 0 at k = 0).
  EXPECT_LT(MaxPositionError(poses, n), 1e-6);
  const GraphServiceStatus status = service.Status();
  EXPECT_EQ(status.counters.applied, 3 * (2 * n));
  EXPECT_EQ(status.counters.rejected, 0);
  EXPECT_EQ(status.keyframes, 3u * n);
  EXPECT_EQ(status.constraints, 3u * n);
  EXPECT_EQ(status.acknowledged.at({StreamKind::kKeyframes, 1}), n);
  EXPECT_EQ(status.acknowledged.at({StreamKind::kConstraints, 2}), n);
  EXPECT_FALSE(service.HasPendingChanges());
}

TEST(GraphServiceTest, DuplicatesAreIgnoredAndGapsReportedUntilClosed) {
  GraphService service;
  const int n = 10;
  ASSERT_EQ(service.Submit(Keyframe(0, 0, 1, Truth(0, 0, n))).verdict, SampleVerdict::kApplied);
  ASSERT_EQ(service.Submit(Between(0, 0, 1, 1, n)).verdict, SampleVerdict::kApplied);
  // The same sequence number again (a retransmission, a restarted writer): ignored.
  const SampleResult again = service.Submit(Between(0, 0, 1, 1, n));
  EXPECT_EQ(again.verdict, SampleVerdict::kDuplicate);
  // 2 and 3 are missing: a gap of 2, acknowledged stays at 1.
  const SampleResult jump = service.Submit(Between(0, 1, 2, 4, n));
  EXPECT_EQ(jump.verdict, SampleVerdict::kApplied);
  EXPECT_EQ(jump.gap_opened, 2);
  EXPECT_EQ(service.Status().acknowledged.at({StreamKind::kConstraints, 0}), 1);
  const SampleResult late = service.Submit(Between(0, 2, 3, 2, n));
  EXPECT_EQ(late.verdict, SampleVerdict::kApplied);
  EXPECT_TRUE(late.closed_gap);
  EXPECT_EQ(service.Status().acknowledged.at({StreamKind::kConstraints, 0}), 2);
  EXPECT_EQ(service.Submit(Between(0, 3, 4, 3, n)).verdict, SampleVerdict::kApplied);
  EXPECT_EQ(service.Submit(Between(0, 3, 4, 3, n)).verdict, SampleVerdict::kDuplicate);
  const GraphServiceStatus status = service.Status();
  EXPECT_EQ(status.acknowledged.at({StreamKind::kConstraints, 0}), 4);
  EXPECT_EQ(status.counters.duplicates, 2);
  EXPECT_EQ(status.counters.gaps, 2);
  EXPECT_EQ(status.counters.gaps_closed, 2);
  EXPECT_EQ(status.constraints, 4u);
}

TEST(GraphServiceTest, MalformedSamplesAreRejectedAndCountedWhileValidOnesApply) {
  GraphService service;
  const int n = 8;
  ASSERT_EQ(service.Submit(Keyframe(0, 0, 1, Truth(0, 0, n))).verdict, SampleVerdict::kApplied);
  SequenceNumber seq = 0;
  struct Case {
    const char* what;
    ConstraintRecord record;
  };
  std::vector<Case> cases;
  auto add = [&](const char* what, auto mutate) {
    ConstraintRecord c = Between(0, 0, 1, ++seq, n);
    mutate(c);
    cases.push_back({what, c});
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  add("not finite", [&](ConstraintRecord& c) { c.T_from_to.translation.x() = nan; });
  add("not a unit quaternion", [](ConstraintRecord& c) { c.T_from_to.rotation.coeffs() *= 1.1; });
  add("information[15]: not finite", [&](ConstraintRecord& c) { c.information(2, 3) = nan; });
  add("information: not positive semi-definite",
      [](ConstraintRecord& c) { c.information(0, 0) = -5.0; });
  add("information: not symmetric",
      [](ConstraintRecord& c) { c.information(0, 1) = 30.0; });  // asymmetric
  add("information is zero", [](ConstraintRecord& c) { c.information.setZero(); });
  add("unknown constraint kind",
      [](ConstraintRecord& c) { c.kind = static_cast<ConstraintKind>(9); });
  add("to itself", [](ConstraintRecord& c) { c.to = c.from; });
  add("neither end is known", [](ConstraintRecord& c) {
    c.from.keyframe = 5;
    c.to.keyframe = 6;
  });
  add("prior constraints are not supported",
      [](ConstraintRecord& c) { c.kind = ConstraintKind::kPrior; });
  for (const Case& c : cases) {
    const SampleResult r = service.Submit(c.record);
    EXPECT_EQ(r.verdict, SampleVerdict::kRejected) << c.what;
    EXPECT_NE(r.reason.find(c.what), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("sequence " + std::to_string(c.record.sequence)), std::string::npos)
        << r.reason;
  }
  ConstraintRecord zero_seq = Between(0, 0, 1, 0, n);
  EXPECT_EQ(service.Submit(zero_seq).verdict, SampleVerdict::kRejected);
  KeyframeRecord bad_keyframe = Keyframe(0, 3, 2, Truth(0, 3, n));
  bad_keyframe.stamp = nan;
  EXPECT_EQ(service.Submit(bad_keyframe).verdict, SampleVerdict::kRejected);
  EXPECT_NE(service.Status().last_error.find("stamp"), std::string::npos);

  // A message that never became a record (malformed on the wire) is rejected by number.
  const StreamKey constraints{StreamKind::kConstraints, 0};
  const SampleResult malformed = service.Reject(constraints, ++seq, "Constraint_.kind: unknown");
  EXPECT_EQ(malformed.verdict, SampleVerdict::kRejected);
  EXPECT_EQ(service.Reject(constraints, seq, "again").verdict, SampleVerdict::kDuplicate);

  // A valid sample after all of them applies, with no gap: the rejected ones used their numbers.
  const SampleResult valid = service.Submit(Between(0, 0, 1, ++seq, n));
  EXPECT_EQ(valid.verdict, SampleVerdict::kApplied);
  EXPECT_EQ(valid.gap_opened, 0);
  const GraphServiceStatus status = service.Status();
  EXPECT_EQ(status.counters.rejected, static_cast<std::int64_t>(cases.size()) + 3);
  EXPECT_EQ(status.counters.duplicates, 1);
  EXPECT_EQ(status.counters.applied, 2);
  EXPECT_EQ(status.constraints, 1u);
  EXPECT_EQ(status.keyframes, 2u);
  EXPECT_EQ(status.last_error, "Constraint_.kind: unknown");  // the latest rejection
  service.Update();
  EXPECT_LT(MaxPositionError(service.Poses(), n), 1e-9);
}

TEST(GraphServiceTest, AConstraintCreatesItsUnknownEndAndTheLateKeyframeKeepsTheEstimate) {
  GraphService service;
  const int n = 12;
  ASSERT_EQ(service.Submit(Keyframe(0, 0, 1, Truth(0, 0, n))).verdict, SampleVerdict::kApplied);
  const SampleResult r = service.Submit(Between(0, 0, 1, 1, n));
  EXPECT_TRUE(r.created_vertex);
  ASSERT_TRUE(service.VertexOf(0, 1).has_value());
  // Announced afterwards with a poor estimate: stored and acknowledged, the graph keeps its own.
  EXPECT_EQ(service.Submit(Keyframe(0, 1, 2, Drifted(0, 5, n))).verdict, SampleVerdict::kApplied);
  // Backwards: the `from` end is the unknown one.
  EXPECT_TRUE(service.Submit(Between(0, 2, 1, 2, n)).created_vertex);
  service.Update();
  EXPECT_LT(MaxPositionError(service.Poses(), n), 1e-9);
  EXPECT_EQ(service.Status().acknowledged.at({StreamKind::kKeyframes, 0}), 2);
}

class GraphServiceStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("cairn_graph_service_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(GraphServiceStoreTest,
       ARestartedServiceContinuesWhereItStoppedAndEndsLikeAnUninterruptedRun) {
  const int n = 30;
  GraphServiceOptions with_store;
  with_store.store_file = dir_ / "graph.db";
  with_store.store_poses_every = 1;

  // Uninterrupted, in memory.
  GraphService reference;
  FeedLoop(reference, 0, n);
  reference.Update(UpdateMode::kFull);

  {  // First half, then the service goes away (its destructor does not checkpoint anything extra).
    GraphService first(with_store);
    for (int k = 0; k < n / 2; ++k) {
      ASSERT_EQ(first.Submit(Keyframe(0, k, k + 1, Drifted(0, k, n))).verdict,
                SampleVerdict::kApplied);
      if (k > 0) {
        ASSERT_EQ(first.Submit(Between(0, k - 1, k, k, n)).verdict, SampleVerdict::kApplied);
      }
      first.Update();
    }
  }
  GraphService second(with_store);
  GraphServiceStatus status = second.Status();
  EXPECT_EQ(status.counters.replayed, 2 * (n / 2) - 1);
  EXPECT_EQ(status.counters.replay_failures, 0);
  EXPECT_EQ(status.acknowledged.at({StreamKind::kKeyframes, 0}), n / 2);
  EXPECT_EQ(status.acknowledged.at({StreamKind::kConstraints, 0}), n / 2 - 1);
  // The producer resends from the beginning (it does not know what arrived): duplicates.
  EXPECT_EQ(second.Submit(Keyframe(0, 0, 1, Drifted(0, 0, n))).verdict, SampleVerdict::kDuplicate);
  EXPECT_EQ(second.Submit(Between(0, 0, 1, 1, n)).verdict, SampleVerdict::kDuplicate);
  for (int k = n / 2; k < n; ++k) {
    ASSERT_EQ(second.Submit(Keyframe(0, k, k + 1, Drifted(0, k, n))).verdict,
              SampleVerdict::kApplied);
    ASSERT_EQ(second.Submit(Between(0, k - 1, k, k, n)).verdict, SampleVerdict::kApplied);
  }
  ASSERT_EQ(second.Submit(Between(0, n - 1, 0, n, n, ConstraintKind::kLoop)).verdict,
            SampleVerdict::kApplied);
  second.Update(UpdateMode::kFull);
  const OptimizedPoses a = reference.Poses(), b = second.Poses();
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    EXPECT_EQ(a.poses[i].keyframe, b.poses[i].keyframe);
    EXPECT_LT(
        (a.poses[i].T_world_keyframe.translation - b.poses[i].T_world_keyframe.translation).norm(),
        1e-7);
    EXPECT_LT(
        a.poses[i].T_world_keyframe.rotation.angularDistance(b.poses[i].T_world_keyframe.rotation),
        1e-7);
  }
  EXPECT_GT(b.revision, 1);  // continued the stored revisions
}

}  // namespace
}  // namespace cairn
