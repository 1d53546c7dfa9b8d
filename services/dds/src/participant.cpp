#include "cairn/dds/participant.h"

#include <map>
#include <mutex>

#include "cairn/dds/config.h"
#include "cairn/dds/error.h"

namespace cairn::dds {

namespace {

// The domains this process created explicitly (with a config), shared by every Participant in
// them. Cyclone allows one explicit creation per domain; deleting the domain deletes all its
// participants, so it goes only with the last Participant.
struct DomainEntry {
  dds_entity_t handle = 0;
  std::string config;
  int users = 0;
};

std::mutex& DomainMutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<std::uint32_t, DomainEntry>& Domains() {
  static std::map<std::uint32_t, DomainEntry> domains;
  return domains;
}

// Registers one more user of `domain_id`, creating the domain with `config` (empty:
// DefaultConfig()) if this process has not created it yet.
void AcquireDomain(std::uint32_t domain_id, const std::string& config) {
  const std::lock_guard<std::mutex> lock(DomainMutex());
  auto it = Domains().find(domain_id);
  if (it != Domains().end()) {
    if (!config.empty() && config != it->second.config)
      throw DdsError("dds_create_domain", DDS_RETCODE_PRECONDITION_NOT_MET,
                     "domain " + std::to_string(domain_id) +
                         " already exists in this process with a different configuration");
    ++it->second.users;
    return;
  }
  const std::string effective = config.empty() ? DefaultConfig() : config;
  const dds_entity_t handle = dds_create_domain(domain_id, effective.c_str());
  if (handle == DDS_RETCODE_PRECONDITION_NOT_MET)
    throw DdsError("dds_create_domain", handle,
                   "domain " + std::to_string(domain_id) +
                       " already exists in this process, created outside cairn::dds::Participant");
  Check(handle, "dds_create_domain", "domain " + std::to_string(domain_id));
  Domains()[domain_id] = DomainEntry{handle, effective, 1};
}

void ReleaseDomain(std::uint32_t domain_id) {
  const std::lock_guard<std::mutex> lock(DomainMutex());
  auto it = Domains().find(domain_id);
  if (it == Domains().end() || --it->second.users > 0) return;
  dds_delete(it->second.handle);  // ignored: nothing to report to in a destructor
  Domains().erase(it);
}

}  // namespace

Participant::Participant(std::uint32_t domain_id, const std::string& config)
    : domain_id_(domain_id) {
  AcquireDomain(domain_id, config);
  holds_domain_ = true;
  try {
    participant_.reset(Check(dds_create_participant(domain_id, nullptr, nullptr),
                             "dds_create_participant", "domain " + std::to_string(domain_id)));
  } catch (...) {
    if (holds_domain_) ReleaseDomain(domain_id);
    throw;
  }
}

Participant::~Participant() {
  participant_.reset();
  if (holds_domain_) ReleaseDomain(domain_id_);
}

}  // namespace cairn::dds
