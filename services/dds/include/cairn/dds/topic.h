#pragma once
// A typed DDS topic.

#include <string>

#include <dds/dds.h>

#include "cairn/dds/entity.h"
#include "cairn/dds/error.h"
#include "cairn/dds/messages.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/qos.h"

namespace cairn::dds {

// Topic `name` of message type Msg in `participant`; by default the name and QoS of
// MessageTraits<Msg> (topics.h, qos.h). Deleted with the participant at the latest.
template <class Msg>
class Topic {
 public:
  explicit Topic(const Participant& participant,
                 const std::string& name = MessageTraits<Msg>::kTopic,
                 const Qos& qos = MessageTraits<Msg>::Qos())
      : name_(name),
        topic_(Check(dds_create_topic(participant.get(), MessageTraits<Msg>::descriptor(),
                                      name.c_str(), qos.get(), nullptr),
                     "dds_create_topic", name)) {}

  dds_entity_t get() const { return topic_.get(); }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  Entity topic_;
};

}  // namespace cairn::dds
