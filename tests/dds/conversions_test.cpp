// Tests of the IDL <-> record conversions (cairn/dds/conversions.h): every field survives a round
// trip, the wire layout is the documented one, and malformed samples are rejected with the field
// named, never crashing.

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cairn/dds/conversions.h"
#include "cairn/dds/error.h"
#include "dds/dds_test_support.h"

namespace cairn::dds {
namespace {

using test::ExpectConstraintEq;
using test::ExpectHeaderEq;
using test::ExpectPoseEq;
using test::SomeConstraint;
using test::SomePose;
using test::SomeRgbdFrame;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Expects convert() to throw a SampleError for `message`.`field` whose text contains `words`.
template <class F>
void ExpectRejected(F convert, const std::string& message, const std::string& field,
                    const std::string& words = "") {
  try {
    convert();
    ADD_FAILURE() << "accepted; expected a rejection of " << message << "." << field;
  } catch (const SampleError& e) {
    EXPECT_EQ(e.message_type(), message);
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(message + "." + field + ": "));
    EXPECT_THAT(e.what(), HasSubstr(words));
  }
}

KeyframeRecord SomeKeyframe() {
  KeyframeRecord r;
  r.stamp = 17.999999999;
  r.robot = 3;
  r.keyframe = 1234567890123ll;
  r.sequence = 42;
  r.T_world_keyframe = SomePose(2.0);
  for (std::uint32_t i = 0; i < 3; ++i) {
    ClusterSummary c;
    c.id = 10 + i;
    c.centroid = Eigen::Vector3d(0.5 * i, -1.0 - i, 2.0 + 0.25 * i);
    c.extent = Eigen::Vector3d(0.1 + i, 0.2, 0.3 * (i + 1));
    c.keypoint_count = 5 * i + 1;
    r.clusters.push_back(c);
  }
  return r;
}

OptimizedPosesRecord SomeOptimizedPoses() {
  OptimizedPosesRecord r;
  r.header = Header{Stamp{100, 200}, "world"};
  r.graph_revision = 9001;
  for (int i = 0; i < 4; ++i) r.poses.push_back(KeyframePose{{i % 2, 100 + i}, SomePose(0.5 * i)});
  return r;
}

NodeStatusRecord SomeStatus() {
  NodeStatusRecord r;
  r.header = Header{Stamp{1, 2}, ""};
  r.node_name = "backend";
  r.health = Health::kWarn;
  r.received = 11;
  r.accepted = 7;
  r.rejected = 2;
  r.duplicates = 1;
  r.gaps = 3;
  r.acknowledged = {{{StreamKind::kKeyframes, 0}, 5},
                    {{StreamKind::kConstraints, 4}, std::int64_t{1} << 40}};
  r.last_error = "Constraint_.kind: unknown value 9";
  return r;
}

// ---- round trips ---------------------------------------------------------------------------

TEST(DdsConversions, ConstraintRoundTripKeepsEveryField) {
  const ConstraintRecord in = SomeConstraint();
  const Outgoing<msg::Constraint> out = ToIdl(in);
  ExpectConstraintEq(in, FromIdl(out.msg));
}

TEST(DdsConversions, ConstraintWireLayoutIsTheDocumentedOne) {
  const ConstraintRecord in = SomeConstraint();
  const msg::Constraint m = ToIdl(in).msg;
  // information[6 * row + col], [translation, rotation] order: row 0 is x, column 3 is rx.
  EXPECT_EQ(m.information[0 * 6 + 3], in.information(0, 3));
  EXPECT_EQ(m.information[5 * 6 + 1], in.information(5, 1));
  // geometry_msgs order: x, y, z, w.
  EXPECT_EQ(m.pose_from_to.orientation.w, in.T_from_to.rotation.w());
  EXPECT_EQ(m.pose_from_to.orientation.x, in.T_from_to.rotation.x());
  EXPECT_EQ(m.pose_from_to.position.z, in.T_from_to.translation.z());
  EXPECT_EQ(m.kind, cairn_msg_dds__Constraint_Constants_KIND_LOOP);
  EXPECT_STREQ(m.header.frame_id, kConstraintFrameId);
  EXPECT_EQ(m.producer_id, 9);
  EXPECT_EQ(m.header.stamp.sec, 1700000123);
  EXPECT_NEAR(m.header.stamp.nanosec, 456789000u, 1000u);
}

TEST(DdsConversions, EveryConstraintKindRoundTrips) {
  for (ConstraintKind kind :
       {ConstraintKind::kOdometry, ConstraintKind::kLoop, ConstraintKind::kPrior}) {
    ConstraintRecord in = SomeConstraint();
    in.kind = kind;
    if (kind == ConstraintKind::kPrior) in.to = in.from;
    EXPECT_EQ(FromIdl(ToIdl(in).msg).kind, kind) << ToString(kind);
  }
}

TEST(DdsConversions, SequenceNumbersBeyondInt64AreRejected) {
  msg::Constraint m = ToIdl(SomeConstraint()).msg;
  m.sequence_number = (std::uint64_t{1} << 63) + 5;
  ExpectRejected([&] { FromIdl(m); }, "Constraint_", "sequence_number", "exceeds 2^63 - 1");
}

TEST(DdsConversions, KeyframeRoundTripKeepsEveryField) {
  const KeyframeRecord in = SomeKeyframe();
  const auto out = ToIdl(in);
  const KeyframeRecord back = FromIdl(out.msg);
  EXPECT_STREQ(out.msg.header.frame_id, kWorldFrameId);
  test::ExpectStampNear(in.stamp, back.stamp);
  EXPECT_EQ(back.robot, in.robot);
  EXPECT_EQ(back.keyframe, in.keyframe);
  EXPECT_EQ(back.sequence, in.sequence);
  ExpectPoseEq(in.T_world_keyframe, back.T_world_keyframe);
  ASSERT_EQ(back.clusters.size(), in.clusters.size());
  for (std::size_t i = 0; i < in.clusters.size(); ++i) {
    EXPECT_EQ(back.clusters[i].id, in.clusters[i].id);
    EXPECT_EQ(back.clusters[i].centroid, in.clusters[i].centroid);
    EXPECT_EQ(back.clusters[i].extent, in.clusters[i].extent);
    EXPECT_EQ(back.clusters[i].keypoint_count, in.clusters[i].keypoint_count);
  }
}

TEST(DdsConversions, OutgoingSurvivesAMove) {
  const KeyframeRecord in = SomeKeyframe();
  auto first = ToIdl(in);
  const auto moved = std::move(first);
  EXPECT_EQ(moved.msg.clusters._buffer, moved.elements.data());
  EXPECT_EQ(FromIdl(moved.msg).clusters.size(), 3u);
}

TEST(DdsConversions, RgbdFrameRoundTripKeepsEveryFieldWithoutCopyingOnSend) {
  const RgbdFrameRecord in = SomeRgbdFrame(4, 3);
  const auto out = ToIdl(in);
  EXPECT_EQ(out.msg.colour._buffer, in.colour.data());  // borrowed, not copied
  EXPECT_FALSE(out.msg.colour._release);
  const RgbdFrameRecord back = FromIdl(out.msg);
  ExpectHeaderEq(in.header, back.header);
  EXPECT_EQ(back.robot, in.robot);
  EXPECT_EQ(back.sequence, in.sequence);
  EXPECT_EQ(back.width, in.width);
  EXPECT_EQ(back.height, in.height);
  EXPECT_EQ(back.colour_encoding, in.colour_encoding);
  EXPECT_EQ(back.depth_encoding, in.depth_encoding);
  EXPECT_EQ(back.colour, in.colour);
  EXPECT_EQ(back.depth, in.depth);
  EXPECT_EQ(back.depth_scale, in.depth_scale);
  EXPECT_EQ(back.fx, in.fx);
  EXPECT_EQ(back.fy, in.fy);
  EXPECT_EQ(back.cx, in.cx);
  EXPECT_EQ(back.cy, in.cy);
}

TEST(DdsConversions, OptimizedPosesRoundTripKeepsEveryField) {
  const OptimizedPosesRecord in = SomeOptimizedPoses();
  const OptimizedPosesRecord back = FromIdl(ToIdl(in).msg);
  ExpectHeaderEq(in.header, back.header);
  EXPECT_EQ(back.graph_revision, in.graph_revision);
  ASSERT_EQ(back.poses.size(), in.poses.size());
  for (std::size_t i = 0; i < in.poses.size(); ++i) {
    EXPECT_EQ(back.poses[i].key, in.poses[i].key);
    ExpectPoseEq(in.poses[i].T_world_keyframe, back.poses[i].T_world_keyframe);
  }
}

TEST(DdsConversions, NodeStatusRoundTripKeepsEveryField) {
  const NodeStatusRecord in = SomeStatus();
  const NodeStatusRecord back = FromIdl(ToIdl(in).msg);
  ExpectHeaderEq(in.header, back.header);
  EXPECT_EQ(back.node_name, in.node_name);
  EXPECT_EQ(back.health, Health::kWarn);
  EXPECT_EQ(back.received, in.received);
  EXPECT_EQ(back.accepted, in.accepted);
  EXPECT_EQ(back.rejected, in.rejected);
  EXPECT_EQ(back.duplicates, in.duplicates);
  EXPECT_EQ(back.gaps, in.gaps);
  ASSERT_EQ(back.acknowledged.size(), 2u);
  EXPECT_EQ(back.acknowledged[0].stream.kind, StreamKind::kKeyframes);
  EXPECT_EQ(back.acknowledged[1].stream.kind, StreamKind::kConstraints);
  EXPECT_EQ(back.acknowledged[1].stream.producer, 4);
  EXPECT_EQ(back.acknowledged[1].sequence, std::int64_t{1} << 40);
  EXPECT_EQ(back.last_error, in.last_error);
}

TEST(DdsConversions, StampFromSeconds) {
  const Stamp tum = Stamp::FromSeconds(1305031102.175304);  // doubles: ~240 ns apart here
  EXPECT_EQ(tum.sec, 1305031102);
  EXPECT_NEAR(tum.nanosec, 175304000.0, 200.0);
  EXPECT_EQ(Stamp::FromSeconds(2.9999999999), (Stamp{3, 0}));  // rounding carries
  EXPECT_EQ(Stamp::FromSeconds(-0.5), (Stamp{-1, 500000000}));
  EXPECT_DOUBLE_EQ((Stamp{12, 250000000}).ToSeconds(), 12.25);
}

// ---- rejections ----------------------------------------------------------------------------

TEST(DdsConversions, RejectsNonFinitePoses) {
  msg::Constraint m = ToIdl(SomeConstraint()).msg;
  m.pose_from_to.position.y = kNaN;
  ExpectRejected([&] { FromIdl(m); }, "Constraint_", "pose_from_to.position.y", "not finite");
  m = ToIdl(SomeConstraint()).msg;
  m.pose_from_to.orientation.w = std::numeric_limits<double>::infinity();
  ExpectRejected([&] { FromIdl(m); }, "Constraint_", "pose_from_to.orientation.w", "not finite");
}

TEST(DdsConversions, RejectsNonUnitQuaternions) {
  const ConstraintRecord good = SomeConstraint();
  msg::Constraint m = ToIdl(good).msg;
  m.pose_from_to.orientation.x *= 1.01;
  ExpectRejected([&] { FromIdl(m); }, "Constraint_", "pose_from_to.orientation",
                 "not a unit quaternion");
  m.pose_from_to.orientation = msg::Quaternion{0, 0, 0, 0};
  ExpectRejected([&] { FromIdl(m); }, "Constraint_", "pose_from_to.orientation", "norm 0");
  // Within tolerance: accepted and normalised exactly.
  m = ToIdl(good).msg;
  m.pose_from_to.orientation.w *= 1 + 1e-8;
  EXPECT_NEAR(FromIdl(m).T_from_to.rotation.norm(), 1.0, 1e-15);
}

TEST(DdsConversions, RejectsEveryNonFiniteInformationEntry) {
  for (int i = 0; i < 36; ++i) {
    msg::Constraint m = ToIdl(SomeConstraint()).msg;
    m.information[i] = kNaN;
    ExpectRejected([&] { FromIdl(m); }, "Constraint_", "information[" + std::to_string(i) + "]",
                   "not finite");
  }
}

TEST(DdsConversions, RejectsIndefiniteAndAsymmetricInformation) {
  ConstraintRecord r = SomeConstraint();
  r.information = ConstraintRecord::Information::Identity();
  r.information(0, 3) = r.information(3, 0) = 2.0;  // eigenvalues -1 and 3
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "Constraint_", "information",
                 "not positive semi-definite (smallest eigenvalue -1)");
  r.information = ConstraintRecord::Information::Identity();
  r.information(2, 2) = -1e-3;
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "Constraint_", "information",
                 "positive semi-definite");
  r.information = test::SomeInformation();
  r.information(1, 4) += 0.5;
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "Constraint_", "information",
                 "not symmetric: element (1,4)");
  // Semi-definite (rank-deficient) and zero information are valid.
  r.information = ConstraintRecord::Information::Zero();
  EXPECT_EQ(FromIdl(ToIdl(r).msg).information, r.information);
  r.information(0, 0) = 4.0;
  EXPECT_EQ(FromIdl(ToIdl(r).msg).information, r.information);
}

TEST(DdsConversions, RejectsUnknownKindsAndInconsistentEnds) {
  msg::Constraint m = ToIdl(SomeConstraint()).msg;
  for (std::uint8_t kind : {std::uint8_t{3}, std::uint8_t{7}, std::uint8_t{255}}) {
    m.kind = kind;
    ExpectRejected([&] { FromIdl(m); }, "Constraint_", "kind",
                   "unknown value " + std::to_string(kind));
  }
  m = ToIdl(SomeConstraint()).msg;
  m.kind = cairn_msg_dds__Constraint_Constants_KIND_PRIOR;
  ExpectRejected([&] { FromIdl(m); }, "Constraint_", "to_keyframe_id", "same keyframe");
  m.kind = cairn_msg_dds__Constraint_Constants_KIND_ODOMETRY;
  m.to_robot_id = m.from_robot_id;
  m.to_keyframe_id = m.from_keyframe_id;
  ExpectRejected([&] { FromIdl(m); }, "Constraint_", "to_keyframe_id", "to itself");
}

TEST(DdsConversions, RejectsBadStamps) {
  msg::Constraint m = ToIdl(SomeConstraint()).msg;
  m.header.stamp.nanosec = 1000000000u;
  ExpectRejected([&] { FromIdl(m); }, "Constraint_", "header.stamp.nanosec", "below 1e9");
}

TEST(DdsConversions, RejectsMalformedKeyframes) {
  const KeyframeRecord good = SomeKeyframe();
  KeyframeRecord r = good;
  r.clusters[1].centroid.y() = kNaN;
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "Keyframe_", "clusters[1].centroid.y");
  r = good;
  r.clusters[2].extent.z() = -0.1;
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "Keyframe_", "clusters[2].extent", "negative");
  r = good;
  r.clusters[2].id = r.clusters[0].id;
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "Keyframe_", "clusters[2].id", "duplicate");
  r = good;
  r.T_world_keyframe.rotation.coeffs() *= 2.0;
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "Keyframe_", "pose_world_keyframe.orientation");
  // A sequence that claims elements but has no buffer.
  auto out = ToIdl(good);
  out.msg.clusters._buffer = nullptr;
  ExpectRejected([&] { FromIdl(out.msg); }, "Keyframe_", "clusters", "without a buffer");
}

TEST(DdsConversions, RejectsMalformedRgbdFrames) {
  const RgbdFrameRecord good = SomeRgbdFrame(4, 3);
  RgbdFrameRecord r = good;
  r.depth.pop_back();
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "RgbdFrame_", "depth",
                 "23 bytes, expected 24 for 4x3 16UC1");
  r = good;
  r.colour_encoding = "yuv422";
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "RgbdFrame_", "colour_encoding", "yuv422");
  r = good;
  r.depth_encoding = "32FC1";  // 4 bytes per pixel: the 16-bit buffer is too small
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "RgbdFrame_", "depth", "expected 48");
  r = good;
  r.fx = 0;
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "RgbdFrame_", "fx", "positive");
  r = good;
  r.depth_scale = kNaN;
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "RgbdFrame_", "depth_scale", "not finite");
  r = good;
  r.cy = -std::numeric_limits<double>::infinity();
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "RgbdFrame_", "cy", "not finite");
  r = good;
  r.width = 0;
  ExpectRejected([&] { FromIdl(ToIdl(r).msg); }, "RgbdFrame_", "width", "is 0");
}

TEST(DdsConversions, RejectsMalformedOptimizedPosesAndStatus) {
  OptimizedPosesRecord poses = SomeOptimizedPoses();
  poses.poses[2].T_world_keyframe.translation.x() = kNaN;
  ExpectRejected([&] { FromIdl(ToIdl(poses).msg); }, "OptimizedPoses_",
                 "poses[2].pose_world_keyframe.position.x");
  auto status = ToIdl(SomeStatus());
  status.msg.health = 9;
  ExpectRejected([&] { FromIdl(status.msg); }, "NodeStatus_", "health", "unknown value 9");
}

TEST(DdsConversions, SampleErrorIsAnInputError) {
  msg::Constraint m = ToIdl(SomeConstraint()).msg;
  m.kind = 200;
  EXPECT_THROW(FromIdl(m), InputError);
}

}  // namespace
}  // namespace cairn::dds
