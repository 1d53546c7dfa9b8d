// Tests of Participant, the loopback configuration, QoS objects and WaitSet
// (cairn/dds/participant.h, config.h, qos.h, waitset.h): failures are exceptions, never aborts.

#include <chrono>
#include <cstdlib>
#include <future>
#include <memory>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cairn/dds/config.h"
#include "cairn/dds/error.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/qos.h"
#include "cairn/dds/waitset.h"
#include "dds/dds_test_samples.h"

namespace cairn::dds {
namespace {

using ::testing::HasSubstr;

TEST(DdsParticipant, LoopbackConfigHasTheDiscoveryAndSizeSettings) {
  const std::string config = LoopbackConfig();
  EXPECT_THAT(config, HasSubstr("<NetworkInterface name=\"lo\"/>"));
  EXPECT_THAT(config, HasSubstr("<AllowMulticast>false</AllowMulticast>"));
  EXPECT_THAT(config, HasSubstr("<ParticipantIndex>auto</ParticipantIndex>"));
  EXPECT_THAT(config, HasSubstr("<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"));
  EXPECT_THAT(config, HasSubstr("<Peer address=\"127.0.0.1\"/>"));
  EXPECT_THAT(config, HasSubstr("<MaxMessageSize>65000B</MaxMessageSize>"));
  EXPECT_THAT(config, HasSubstr("<SocketReceiveBufferSize max=\"8MB\"/>"));
}

TEST(DdsParticipant, DefaultConfigPrefersCycloneDdsUri) {
  const char* saved = std::getenv("CYCLONEDDS_URI");
  const std::string saved_value = saved != nullptr ? saved : "";
  setenv("CYCLONEDDS_URI", "file:///etc/cairn/cyclone.xml", 1);
  EXPECT_EQ(DefaultConfig(), "file:///etc/cairn/cyclone.xml");
  unsetenv("CYCLONEDDS_URI");
  EXPECT_EQ(DefaultConfig(), LoopbackConfig());
  if (saved != nullptr) setenv("CYCLONEDDS_URI", saved_value.c_str(), 1);
}

TEST(DdsParticipant, CreatesAndJoinsADomain) {
  const Participant first(test::TestDomain(), LoopbackConfig());
  EXPECT_GT(first.get(), 0);
  EXPECT_EQ(first.domain_id(), test::TestDomain());
  const Participant same_config(test::TestDomain(), LoopbackConfig());
  const Participant no_config(test::TestDomain(), "");  // joins the existing domain
  EXPECT_GT(same_config.get(), 0);
  EXPECT_GT(no_config.get(), 0);
}

TEST(DdsParticipant, AnEmptyConfigMeansTheDefaultConfigNotCyclones) {
  if (std::getenv("CYCLONEDDS_URI") != nullptr) GTEST_SKIP() << "CYCLONEDDS_URI is set";
  const Participant first(test::TestDomain(), "");  // creates the domain with LoopbackConfig()
  const Participant second(test::TestDomain(), LoopbackConfig());  // so this config matches
  EXPECT_GT(second.get(), 0);
}

TEST(DdsParticipant, OutlivesTheParticipantThatCreatedTheDomain) {
  auto first = std::make_unique<Participant>(test::TestDomain(), LoopbackConfig());
  const Participant second(test::TestDomain(), LoopbackConfig());
  first.reset();
  // The domain must still exist: the second participant can still create entities.
  WaitSet waitset(second);
  EXPECT_TRUE(waitset.Wait(std::chrono::milliseconds(1)).timed_out());
}

TEST(DdsParticipant, RejectsADifferentConfigForAnExistingDomain) {
  const Participant first(test::TestDomain(), LoopbackConfig());
  LoopbackOptions other;
  other.max_message_size_bytes = 14720;
  try {
    const Participant second(test::TestDomain(), LoopbackConfig(other));
    ADD_FAILURE() << "a second configuration for one domain was accepted";
  } catch (const DdsError& e) {
    EXPECT_EQ(e.call(), "dds_create_domain");
    EXPECT_EQ(e.retcode(), DDS_RETCODE_PRECONDITION_NOT_MET);
    EXPECT_THAT(e.what(), HasSubstr("different configuration"));
  }
}

TEST(DdsParticipant, AMissingConfigFileIsAnErrorNotAnAbort) {
  try {
    const Participant p(test::TestDomain() + 1, "file:///nonexistent/cairn-cyclonedds.xml");
    ADD_FAILURE() << "a missing configuration file was accepted";
  } catch (const DdsError& e) {
    EXPECT_LT(e.retcode(), 0);
    EXPECT_THAT(e.what(), HasSubstr("failed"));
    EXPECT_THAT(e.what(), HasSubstr("domain " + std::to_string(test::TestDomain() + 1)));
  }
}

TEST(DdsParticipant, ADomainIdOutOfPortRangeIsAnError) {
  // Ports 7400 + 250 * domain + ... exceed 65535 from domain 233 on (notes/dds.md).
  EXPECT_THROW(Participant(233, LoopbackConfig()), DdsError);
}

TEST(DdsParticipant, DdsErrorNamesTheCallAndTheReturnCode) {
  const DdsError e("dds_write", DDS_RETCODE_TIMEOUT, "rt/cairn/keyframes");
  EXPECT_EQ(e.call(), "dds_write");
  EXPECT_THAT(e.what(), HasSubstr("dds_write failed: "));
  EXPECT_THAT(e.what(), HasSubstr(dds_strretcode(DDS_RETCODE_TIMEOUT)));
  EXPECT_THAT(e.what(), HasSubstr("rt/cairn/keyframes"));
  EXPECT_THROW(Check(DDS_RETCODE_BAD_PARAMETER, "dds_take"), DdsError);
  EXPECT_EQ(Check(5, "dds_take"), 5);
}

TEST(DdsQos, ProfilesSetTheTopicTablePolicies) {
  dds_reliability_kind_t reliability{};
  dds_duration_t blocking = 0;
  dds_history_kind_t history{};
  std::int32_t depth = 0;
  dds_durability_kind_t durability{};

  const Qos poses = OptimizedPosesQos();
  ASSERT_TRUE(dds_qget_reliability(poses.get(), &reliability, &blocking));
  EXPECT_EQ(reliability, DDS_RELIABILITY_RELIABLE);
  EXPECT_EQ(blocking, kMaxBlocking);
  ASSERT_TRUE(dds_qget_history(poses.get(), &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 1);
  ASSERT_TRUE(dds_qget_durability(poses.get(), &durability));
  EXPECT_EQ(durability, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_duration_t cleanup = 0;
  dds_history_kind_t service_history{};
  std::int32_t service_depth = 0, max_samples = 0, max_instances = 0, max_per_instance = 0;
  ASSERT_TRUE(dds_qget_durability_service(poses.get(), &cleanup, &service_history, &service_depth,
                                          &max_samples, &max_instances, &max_per_instance));
  EXPECT_EQ(service_history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(service_depth, 1);

  const Qos constraints = ConstraintsQos();
  ASSERT_TRUE(dds_qget_history(constraints.get(), &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_ALL);
  ASSERT_TRUE(dds_qget_durability(constraints.get(), &durability));
  EXPECT_EQ(durability, DDS_DURABILITY_TRANSIENT_LOCAL);
  ASSERT_TRUE(dds_qget_durability_service(constraints.get(), &cleanup, &service_history,
                                          &service_depth, &max_samples, &max_instances,
                                          &max_per_instance));
  EXPECT_EQ(service_history, DDS_HISTORY_KEEP_ALL);

  const Qos keyframes = KeyframesQos();
  ASSERT_TRUE(dds_qget_history(keyframes.get(), &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_ALL);
  ASSERT_TRUE(dds_qget_durability(keyframes.get(), &durability));
  EXPECT_EQ(durability, DDS_DURABILITY_TRANSIENT_LOCAL);

  const Qos rgbd = RgbdQos();
  ASSERT_TRUE(dds_qget_history(rgbd.get(), &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 2);

  const Qos status = StatusQos();
  ASSERT_TRUE(dds_qget_reliability(status.get(), &reliability, &blocking));
  EXPECT_EQ(reliability, DDS_RELIABILITY_RELIABLE);
  ASSERT_TRUE(dds_qget_history(status.get(), &history, &depth));
  EXPECT_EQ(depth, 1);

  bool autodispose = true;
  ASSERT_TRUE(dds_qget_writer_data_lifecycle(status.get(), &autodispose));
  EXPECT_FALSE(autodispose);
}

TEST(DdsWaitSet, TimesOutAndWakesOnShutdown) {
  const Participant participant(test::TestDomain(), LoopbackConfig());
  const WaitSet waitset(participant);
  EXPECT_TRUE(waitset.Wait(std::chrono::milliseconds(10)).timed_out());
  EXPECT_FALSE(waitset.ShutdownRequested());

  const auto start = std::chrono::steady_clock::now();
  auto waiting =
      std::async(std::launch::async, [&] { return waitset.Wait(std::chrono::minutes(5)); });
  waitset.RequestShutdown();
  const WaitResult woken = waiting.get();
  EXPECT_TRUE(woken.shutdown);
  EXPECT_TRUE(woken.triggered.empty());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::minutes(1));  // not the timeout
  EXPECT_TRUE(waitset.ShutdownRequested());
  EXPECT_TRUE(waitset.Wait(std::chrono::minutes(5)).shutdown);  // stays requested
}

}  // namespace
}  // namespace cairn::dds
