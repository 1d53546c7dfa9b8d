#include "cairn/dds/waitset.h"

#include "cairn/dds/error.h"

namespace cairn::dds {

WaitSet::WaitSet(const Participant& participant)
    : waitset_(Check(dds_create_waitset(participant.get()), "dds_create_waitset")),
      guard_(Check(dds_create_guardcondition(participant.get()), "dds_create_guardcondition")) {
  guard_id_ = static_cast<dds_attach_t>(guard_.get());
  Check(dds_waitset_attach(waitset_.get(), guard_.get(), guard_id_), "dds_waitset_attach",
        "shutdown guard");
}

void WaitSet::Attach(dds_entity_t condition, dds_attach_t id) {
  Check(dds_waitset_attach(waitset_.get(), condition, id), "dds_waitset_attach");
  ++attached_;
}

void WaitSet::Detach(dds_entity_t condition) {
  Check(dds_waitset_detach(waitset_.get(), condition), "dds_waitset_detach");
  --attached_;
}

WaitResult WaitSet::Wait(std::chrono::milliseconds timeout) const {
  std::vector<dds_attach_t> fired(attached_);
  const dds_return_t n = Check(
      dds_waitset_wait(waitset_.get(), fired.data(), fired.size(), DDS_MSECS(timeout.count())),
      "dds_waitset_wait");
  WaitResult result;
  for (dds_return_t i = 0; i < n && static_cast<std::size_t>(i) < fired.size(); ++i) {
    if (fired[static_cast<std::size_t>(i)] == guard_id_)
      result.shutdown = true;
    else
      result.triggered.push_back(fired[static_cast<std::size_t>(i)]);
  }
  return result;
}

void WaitSet::RequestShutdown() const {
  Check(dds_set_guardcondition(guard_.get(), true), "dds_set_guardcondition");
}

bool WaitSet::ShutdownRequested() const {
  bool triggered = false;
  Check(dds_read_guardcondition(guard_.get(), &triggered), "dds_read_guardcondition");
  return triggered;
}

}  // namespace cairn::dds
