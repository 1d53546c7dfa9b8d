#pragma once
// A DDS domain participant with an explicit domain id and Cyclone configuration.

#include <cstdint>
#include <string>
#include <utility>

#include <dds/dds.h>

#include "cairn/dds/entity.h"

namespace cairn::dds {

// Creates (or joins) domain `domain_id` of this process and a participant in it.
//
// `config` is a Cyclone DDS configuration in the syntax of CYCLONEDDS_URI: XML fragments and/or
// file names or file:// URIs, comma separated (see LoopbackConfig() and DefaultConfig() in
// config.h); empty means DefaultConfig() (CYCLONEDDS_URI if set, else the loopback config), never
// Cyclone's built-in default, which would pick a multicast interface such as eth0. The first
// Participant of a domain in a process creates the domain with its config; later ones join it
// and must pass the same config or an empty one, else DdsError. The domain is deleted with the
// last Participant of this process that uses it.
//
// Throws DdsError (call name and return code) if Cyclone refuses, e.g. a missing config file,
// an invalid domain id (ports out of range above 232) or no free participant index.
class Participant {
 public:
  Participant(std::uint32_t domain_id, const std::string& config);
  ~Participant();
  Participant(Participant&& other) noexcept
      : domain_id_(other.domain_id_),
        holds_domain_(std::exchange(other.holds_domain_, false)),
        participant_(std::move(other.participant_)) {}
  Participant& operator=(Participant&&) = delete;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t get() const { return participant_.get(); }
  std::uint32_t domain_id() const { return domain_id_; }

 private:
  std::uint32_t domain_id_;
  bool holds_domain_ = false;
  Entity participant_;
};

}  // namespace cairn::dds
