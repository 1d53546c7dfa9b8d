// A second process for the cross-process DDS tests (tests/dds/cross_process_test.cpp):
//
//   cairn_dds_test_helper constraint|rgbd DOMAIN TOPIC
//
// joins DOMAIN over the loopback configuration, waits for one reader on TOPIC, writes the test
// sample (dds_test_samples.h) and waits until it is acknowledged. Exit codes: 0 sent and
// acknowledged, 1 usage, 2 no reader within the timeout, 3 not acknowledged, 4 a DDS error.

#include <chrono>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "cairn/dds/config.h"
#include "cairn/dds/conversions.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/topic.h"
#include "cairn/dds/writer.h"
#include "dds/dds_test_samples.h"

namespace {

constexpr std::chrono::seconds kTimeout(60);  // generous: the machine may be loaded

template <class Msg, class Record>
int Send(const cairn::dds::Participant& participant, const std::string& topic_name,
         const Record& record) {
  const cairn::dds::Topic<Msg> topic(participant, topic_name);
  const cairn::dds::Writer<Msg> writer(participant, topic);
  if (!writer.WaitForReaders(1, kTimeout)) return 2;
  const auto out = cairn::dds::ToIdl(record);
  writer.Write(out.msg);
  return writer.WaitForAcks(kTimeout) ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: cairn_dds_test_helper constraint|rgbd DOMAIN TOPIC\n";
    return 1;
  }
  const std::string mode = argv[1];
  const auto domain = static_cast<std::uint32_t>(std::strtoul(argv[2], nullptr, 10));
  try {
    const cairn::dds::Participant participant(domain, cairn::dds::LoopbackConfig());
    if (mode == "constraint")
      return Send<cairn::dds::msg::Constraint>(participant, argv[3],
                                               cairn::dds::test::SomeConstraint());
    if (mode == "rgbd")
      return Send<cairn::dds::msg::RgbdFrame>(participant, argv[3],
                                              cairn::dds::test::SomeRgbdFrame(640, 480));
    std::cerr << "cairn_dds_test_helper: unknown mode " << mode << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "cairn_dds_test_helper: " << e.what() << "\n";
    return 4;
  }
}
