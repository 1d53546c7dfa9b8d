#pragma once
// Shared by the DDS tests: unique topic names and field-by-field comparisons.

#include <unistd.h>

#include <string>

#include <gtest/gtest.h>

#include "cairn/dds/records.h"
#include "dds/dds_test_samples.h"

namespace cairn::dds::test {

// `base` made unique to this process and test, e.g. "rt/cairn/constraints_4711_LateJoiner".
inline std::string TopicName(const std::string& base) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return base + "_" + std::to_string(getpid()) + "_" + (info != nullptr ? info->name() : "x");
}

inline void ExpectPoseEq(const Pose3& expected, const Pose3& actual) {
  EXPECT_EQ(expected.translation.x(), actual.translation.x());
  EXPECT_EQ(expected.translation.y(), actual.translation.y());
  EXPECT_EQ(expected.translation.z(), actual.translation.z());
  // FromIdl normalises the quaternion; a unit input changes by round-off at most.
  EXPECT_NEAR(expected.rotation.w(), actual.rotation.w(), 1e-15);
  EXPECT_NEAR(expected.rotation.x(), actual.rotation.x(), 1e-15);
  EXPECT_NEAR(expected.rotation.y(), actual.rotation.y(), 1e-15);
  EXPECT_NEAR(expected.rotation.z(), actual.rotation.z(), 1e-15);
}

inline void ExpectHeaderEq(const Header& expected, const Header& actual) {
  EXPECT_EQ(expected.stamp.sec, actual.stamp.sec);
  EXPECT_EQ(expected.stamp.nanosec, actual.stamp.nanosec);
  EXPECT_EQ(expected.frame_id, actual.frame_id);
}

// Record stamps travel as builtin_interfaces/Time (nanoseconds): equal to well below a microsecond.
inline void ExpectStampNear(double expected, double actual) { EXPECT_NEAR(expected, actual, 1e-6); }

inline void ExpectConstraintEq(const ConstraintRecord& expected, const ConstraintRecord& actual) {
  ExpectStampNear(expected.stamp, actual.stamp);
  EXPECT_EQ(expected.producer, actual.producer);
  EXPECT_EQ(expected.from.robot, actual.from.robot);
  EXPECT_EQ(expected.from.keyframe, actual.from.keyframe);
  EXPECT_EQ(expected.to.robot, actual.to.robot);
  EXPECT_EQ(expected.to.keyframe, actual.to.keyframe);
  EXPECT_EQ(expected.kind, actual.kind);
  ExpectPoseEq(expected.T_from_to, actual.T_from_to);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      EXPECT_EQ(expected.information(i, j), actual.information(i, j)) << i << "," << j;
  EXPECT_EQ(expected.sequence, actual.sequence);
  EXPECT_EQ(expected.fallback, actual.fallback);
}

}  // namespace cairn::dds::test
