#pragma once
// Bounded polling for conditions that Cyclone reports only as status (matching).

#include <chrono>
#include <thread>

namespace cairn::dds {

// Calls `done` every few milliseconds until it returns true (-> true) or `timeout` passes
// (-> false; `done` is called once more at the deadline).
template <class Predicate>
bool PollUntil(Predicate done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return done();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace cairn::dds
