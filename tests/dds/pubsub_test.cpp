// Publish/take within one process over the loopback configuration (cairn/dds/writer.h,
// reader.h): every field arrives, transient-local late joiners get the history the QoS promises,
// large RGB-D frames arrive intact. Each test uses its own topic names in the process's domain.

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cairn/dds/config.h"
#include "cairn/dds/conversions.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/reader.h"
#include "cairn/dds/topic.h"
#include "cairn/dds/writer.h"
#include "dds/dds_test_support.h"
#include "dds/dds_test_wait.h"

namespace cairn::dds {
namespace {

using test::kTimeout;
using test::TakeRecords;
using test::TopicName;

class DdsPubSub : public ::testing::Test {
 protected:
  Participant participant_{test::TestDomain(), LoopbackConfig()};
};

TEST_F(DdsPubSub, ConstraintsArriveInOrderWithEveryField) {
  const Topic<msg::Constraint> topic(participant_, TopicName(topics::kConstraints));
  const Reader<msg::Constraint> reader(participant_, topic);
  const Writer<msg::Constraint> writer(participant_, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, kTimeout));

  std::vector<ConstraintRecord> sent;
  for (std::uint64_t seq = 1; seq <= 5; ++seq) {
    ConstraintRecord r = test::SomeConstraint();
    r.sequence = static_cast<SequenceNumber>(seq);
    r.to.keyframe = 100 + static_cast<VertexId>(seq);
    writer.Write(ToIdl(r).msg);
    sent.push_back(r);
  }
  const std::vector<ConstraintRecord> got = TakeRecords(participant_, reader, sent.size());
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) test::ExpectConstraintEq(sent[i], got[i]);
  EXPECT_EQ(reader.IncompatibleQosCount(), 0u);
}

TEST_F(DdsPubSub, AReaderInASecondParticipantReceivesToo) {
  const Participant other(test::TestDomain(), LoopbackConfig());
  const std::string name = TopicName(topics::kStatus);
  const Topic<msg::NodeStatus> topic(participant_, name);
  const Topic<msg::NodeStatus> other_topic(other, name);
  const Reader<msg::NodeStatus> reader(other, other_topic);
  const Writer<msg::NodeStatus> writer(participant_, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, kTimeout));
  ASSERT_TRUE(reader.WaitForWriters(1, kTimeout));

  NodeStatusRecord status;
  status.node_name = "frontend";
  status.health = Health::kError;
  status.rejected = 3;
  status.acknowledged = {{{StreamKind::kKeyframes, 1}, 10}, {{StreamKind::kConstraints, 2}, 20}};
  status.last_error = "boom";
  writer.Write(ToIdl(status).msg);
  const auto got = TakeRecords(other, reader, 1);  // the waitset must be the reader's participant's
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].node_name, "frontend");
  EXPECT_EQ(got[0].health, Health::kError);
  EXPECT_EQ(got[0].rejected, 3u);
  ASSERT_EQ(got[0].acknowledged.size(), 2u);
  EXPECT_EQ(got[0].acknowledged[1].sequence, 20);
  EXPECT_EQ(got[0].last_error, "boom");
}

TEST_F(DdsPubSub, LateJoinerGetsOnlyTheLastOptimizedPoses) {
  const Participant late(test::TestDomain(), LoopbackConfig());
  const std::string name = TopicName(topics::kOptimizedPoses);
  const Topic<msg::OptimizedPoses> topic(participant_, name);
  const Writer<msg::OptimizedPoses> writer(participant_, topic);
  for (std::uint64_t revision = 1; revision <= 5; ++revision) {
    OptimizedPosesRecord r;
    r.header.frame_id = "world";
    r.graph_revision = revision;
    for (int i = 0; i < static_cast<int>(revision); ++i)
      r.poses.push_back(KeyframePose{{0, i}, test::SomePose(revision + 0.1 * i)});
    writer.Write(ToIdl(r).msg);
  }

  // Joins after every write, in another participant.
  const Topic<msg::OptimizedPoses> late_topic(late, name);
  const Reader<msg::OptimizedPoses> reader(late, late_topic);
  const auto got = TakeRecords(late, reader, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].graph_revision, 5u);
  ASSERT_EQ(got[0].poses.size(), 5u);
  test::ExpectPoseEq(test::SomePose(5 + 0.4), got[0].poses[4].T_world_keyframe);
  // Keep-last 1: nothing older is waiting behind it.
  EXPECT_TRUE(reader.Take().empty());
}

TEST_F(DdsPubSub, LateJoinerGetsEveryConstraint) {
  const Participant late(test::TestDomain(), LoopbackConfig());
  const std::string name = TopicName(topics::kConstraints);
  const Topic<msg::Constraint> topic(participant_, name);
  const Writer<msg::Constraint> writer(participant_, topic);
  constexpr std::uint64_t kCount = 50;
  for (std::uint64_t seq = 1; seq <= kCount; ++seq) {
    ConstraintRecord r = test::SomeConstraint();
    r.sequence = static_cast<SequenceNumber>(seq);
    writer.Write(ToIdl(r).msg);
  }
  const Topic<msg::Constraint> late_topic(late, name);
  const Reader<msg::Constraint> reader(late, late_topic);
  const auto got = TakeRecords(late, reader, kCount);
  ASSERT_EQ(got.size(), kCount);
  for (std::uint64_t i = 0; i < kCount; ++i)
    EXPECT_EQ(got[i].sequence, static_cast<SequenceNumber>(i + 1));
}

TEST_F(DdsPubSub, LargeRgbdFrameArrivesIntact) {
  const Topic<msg::RgbdFrame> topic(participant_, TopicName(topics::kRgbd));
  const Reader<msg::RgbdFrame> reader(participant_, topic);
  const Writer<msg::RgbdFrame> writer(participant_, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, kTimeout));
  const RgbdFrameRecord frame = test::SomeRgbdFrame(640, 480);
  writer.Write(ToIdl(frame).msg);
  const auto got = TakeRecords(participant_, reader, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].width, 640u);
  EXPECT_EQ(got[0].height, 480u);
  EXPECT_EQ(got[0].colour_encoding, frame.colour_encoding);
  EXPECT_EQ(got[0].depth_encoding, frame.depth_encoding);
  EXPECT_TRUE(got[0].colour == frame.colour);  // not EXPECT_EQ: 900 KB would be printed
  EXPECT_TRUE(got[0].depth == frame.depth);
  EXPECT_EQ(got[0].fy, frame.fy);
}

TEST_F(DdsPubSub, LoansAreReturnedAndTakeNeverBlocks) {
  const Topic<msg::Keyframe> topic(participant_, TopicName(topics::kKeyframes));
  const Reader<msg::Keyframe> reader(participant_, topic);
  const Writer<msg::Keyframe> writer(participant_, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, kTimeout));
  EXPECT_TRUE(reader.Take().empty());
  KeyframeRecord r;
  r.clusters.resize(2);
  r.clusters[1].id = 1;
  constexpr std::uint64_t kCount = 300;  // more than one Take's worth, many loans in a row
  for (std::uint64_t seq = 1; seq <= kCount; ++seq) {
    r.sequence = static_cast<SequenceNumber>(seq);
    writer.Write(ToIdl(r).msg);
  }
  const auto got = TakeRecords(participant_, reader, kCount);
  ASSERT_EQ(got.size(), kCount);
  EXPECT_EQ(got.back().sequence, static_cast<SequenceNumber>(kCount));
  EXPECT_EQ(got.back().clusters.size(), 2u);
}

// Cyclone 0.10 keeps a reader's loan and, when a Take asks for fewer samples than an earlier one,
// writes a pointer per sample of the larger loan: Reader::Take must give it room (a heap overrun,
// then a double free, before the fix; AddressSanitizer reports it at once).
TEST_F(DdsPubSub, ASmallerTakeAfterALargerOneIsSafe) {
  const Topic<msg::Keyframe> topic(participant_, TopicName(topics::kKeyframes));
  const Reader<msg::Keyframe> reader(participant_, topic);
  const Writer<msg::Keyframe> writer(participant_, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, kTimeout));
  KeyframeRecord r;
  auto write = [&](SequenceNumber first, SequenceNumber count) {
    for (SequenceNumber s = first; s < first + count; ++s) {
      r.sequence = s;
      writer.Write(ToIdl(r).msg);
    }
  };
  std::vector<SequenceNumber> got;
  auto take = [&](std::uint32_t max_samples) {
    reader.Take(max_samples).ForEachValid([&](const msg::Keyframe& m) {
      got.push_back(FromIdl(m).sequence);
    });
  };
  write(1, 3);
  ASSERT_TRUE(PollUntil(
      [&] {
        take(256);
        return got.size() == 3;
      },
      kTimeout));
  got.clear();
  write(4, 5);
  ASSERT_TRUE(PollUntil(
      [&] {
        take(2);
        return got.size() == 5;
      },
      kTimeout));
  EXPECT_EQ(got, (std::vector<SequenceNumber>{4, 5, 6, 7, 8}));
}

}  // namespace
}  // namespace cairn::dds
