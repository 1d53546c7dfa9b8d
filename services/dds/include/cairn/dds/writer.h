#pragma once
// A typed DDS data writer.

#include <chrono>
#include <cstdint>
#include <string>

#include <dds/dds.h>

#include "cairn/dds/entity.h"
#include "cairn/dds/error.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/qos.h"
#include "cairn/dds/topic.h"
#include "cairn/dds/wait.h"

namespace cairn::dds {

template <class Msg>
class Writer {
 public:
  // A writer on `topic` with `qos` (default: the topic's profile, MessageTraits<Msg>::Qos()).
  Writer(const Participant& participant, const Topic<Msg>& topic,
         const Qos& qos = MessageTraits<Msg>::Qos())
      : topic_name_(topic.name()),
        writer_(Check(dds_create_writer(participant.get(), topic.get(), qos.get(), nullptr),
                      "dds_create_writer", topic.name())) {}

  // Serialises and sends `sample` (synchronously: the sample's memory is the caller's again on
  // return). Throws DdsError, e.g. TIMEOUT when a reliable keep-all history stays full for
  // kMaxBlocking.
  void Write(const Msg& sample) const {
    Check(dds_write(writer_.get(), &sample), "dds_write", topic_name_);
  }

  // Readers currently matched.
  std::uint32_t MatchedReaders() const {
    dds_publication_matched_status_t status{};
    Check(dds_get_publication_matched_status(writer_.get(), &status),
          "dds_get_publication_matched_status", topic_name_);
    return status.current_count;
  }

  // Waits until at least `count` readers are matched; false on timeout.
  bool WaitForReaders(std::uint32_t count, std::chrono::milliseconds timeout) const {
    return PollUntil([&] { return MatchedReaders() >= count; }, timeout);
  }

  // Waits until every matched reliable reader acknowledged every sample; false on timeout.
  bool WaitForAcks(std::chrono::milliseconds timeout) const {
    const dds_return_t rc = dds_wait_for_acks(writer_.get(), DDS_MSECS(timeout.count()));
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    Check(rc, "dds_wait_for_acks", topic_name_);
    return true;
  }

  dds_entity_t get() const { return writer_.get(); }

 private:
  std::string topic_name_;
  Entity writer_;
};

}  // namespace cairn::dds
