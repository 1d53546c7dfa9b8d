// Samples sent by another process (helper/dds_test_helper.cpp) over the loopback configuration
// arrive with every field intact: a Constraint, and a 640x480 RGB-D frame (about 1.5 MB, many
// datagrams).

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cairn/dds/config.h"
#include "cairn/dds/conversions.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/reader.h"
#include "cairn/dds/topic.h"
#include "dds/dds_test_support.h"
#include "dds/dds_test_wait.h"

extern char** environ;

namespace cairn::dds {
namespace {

// The helper process, killed if it is still running when the test ends.
class Helper {
 public:
  Helper(const std::string& mode, std::uint32_t domain, const std::string& topic) {
    std::vector<std::string> args = {CAIRN_DDS_TEST_HELPER, mode, std::to_string(domain), topic};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(&a[0]);
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~Helper() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }

  // The exit code, or -1 if it did not exit normally within `timeout`.
  int Wait(std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (pid_ > 0) {
      int status = 0;
      const pid_t done = waitpid(pid_, &status, WNOHANG);
      if (done == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      if (std::chrono::steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
};

TEST(DdsCrossProcess, ConstraintArrivesWithEveryField) {
  const Participant participant(test::TestDomain(), LoopbackConfig());
  const std::string name = test::TopicName(topics::kConstraints);
  const Topic<msg::Constraint> topic(participant, name);
  const Reader<msg::Constraint> reader(participant, topic);
  Helper helper("constraint", test::TestDomain(), name);
  ASSERT_TRUE(helper.started()) << CAIRN_DDS_TEST_HELPER;

  const auto got = test::TakeRecords(participant, reader, 1);
  ASSERT_EQ(got.size(), 1u) << "nothing arrived from the helper process";
  test::ExpectConstraintEq(test::SomeConstraint(), got[0]);
  EXPECT_EQ(helper.Wait(test::kTimeout), 0);
  EXPECT_EQ(reader.IncompatibleQosCount(), 0u);
}

TEST(DdsCrossProcess, LargeRgbdFrameArrivesIntact) {
  const Participant participant(test::TestDomain(), LoopbackConfig());
  const std::string name = test::TopicName(topics::kRgbd);
  const Topic<msg::RgbdFrame> topic(participant, name);
  const Reader<msg::RgbdFrame> reader(participant, topic);
  Helper helper("rgbd", test::TestDomain(), name);
  ASSERT_TRUE(helper.started()) << CAIRN_DDS_TEST_HELPER;

  const auto got = test::TakeRecords(participant, reader, 1);
  ASSERT_EQ(got.size(), 1u) << "nothing arrived from the helper process";
  const RgbdFrameRecord expected = test::SomeRgbdFrame(640, 480);
  const RgbdFrameRecord& frame = got[0];
  test::ExpectHeaderEq(expected.header, frame.header);
  EXPECT_EQ(frame.robot, expected.robot);
  EXPECT_EQ(frame.sequence, expected.sequence);
  EXPECT_EQ(frame.width, 640u);
  EXPECT_EQ(frame.height, 480u);
  EXPECT_EQ(frame.colour_encoding, expected.colour_encoding);
  EXPECT_EQ(frame.depth_encoding, expected.depth_encoding);
  EXPECT_EQ(frame.colour.size(), 640u * 480u * 3u);
  EXPECT_EQ(frame.depth.size(), 640u * 480u * 2u);
  EXPECT_TRUE(frame.colour == expected.colour);  // not EXPECT_EQ: megabytes would be printed
  EXPECT_TRUE(frame.depth == expected.depth);
  EXPECT_EQ(frame.depth_scale, expected.depth_scale);
  EXPECT_EQ(frame.fx, expected.fx);
  EXPECT_EQ(frame.fy, expected.fy);
  EXPECT_EQ(frame.cx, expected.cx);
  EXPECT_EQ(frame.cy, expected.cy);
  EXPECT_EQ(helper.Wait(test::kTimeout), 0);
}

}  // namespace
}  // namespace cairn::dds
