#pragma once
// A DDS waitset with a bounded timeout and a guard condition for shutdown.

#include <chrono>
#include <vector>

#include <dds/dds.h>

#include "cairn/dds/entity.h"
#include "cairn/dds/participant.h"

namespace cairn::dds {

// What one WaitSet::Wait returned.
struct WaitResult {
  bool shutdown = false;                // RequestShutdown() was called (now or earlier)
  std::vector<dds_attach_t> triggered;  // the ids of the attached conditions that fired
  bool timed_out() const { return !shutdown && triggered.empty(); }
};

// Typical node loop:
//   WaitSet waitset(participant);
//   waitset.Attach(constraints_reader, kConstraints);
//   while (true) {
//     WaitResult r = waitset.Wait(std::chrono::milliseconds(100));
//     if (r.shutdown || stop_flag) break;       // stop_flag: set by a signal handler
//     for (dds_attach_t id : r.triggered) ...   // take from the reader with that id
//   }
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  WaitSet(WaitSet&&) = default;
  WaitSet& operator=(WaitSet&&) = default;

  // Attaches a condition (a reader's condition(), a guard or status condition) under `id`.
  // Attaching a Reader attaches its read condition. The condition must belong to this waitset's
  // participant (else DdsError, BAD_PARAMETER).
  void Attach(dds_entity_t condition, dds_attach_t id);
  template <class ReaderT>
  void Attach(const ReaderT& reader, dds_attach_t id) {
    Attach(reader.condition(), id);
  }
  void Detach(dds_entity_t condition);

  // Blocks until an attached condition triggers, shutdown is requested or `timeout` passes.
  WaitResult Wait(std::chrono::milliseconds timeout) const;

  // Wakes every Wait (now and later) with shutdown = true. Thread-safe; not async-signal-safe
  // (from a signal handler set a flag instead: Wait's timeout bounds how late it is seen).
  void RequestShutdown() const;
  bool ShutdownRequested() const;

 private:
  Entity waitset_;
  Entity guard_;
  dds_attach_t guard_id_ = 0;  // the guard's attach id: its own handle (never a small id)
  std::size_t attached_ = 1;   // conditions attached, the guard included
};

}  // namespace cairn::dds
