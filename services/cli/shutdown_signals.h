#pragma once
// Clean shutdown of a long-running command on SIGINT and SIGTERM.
//
// A signal handler (async-signal-safe: it only stores the signal number in a lock-free atomic and
// writes one byte to a pipe) wakes a watcher thread, which sets stop() and calls the callback given
// to OnSignal (e.g. a node's Wake()) outside the handler, so the callback may do anything. The
// previous handlers are restored on destruction. One instance per process at a time.

#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

#include <signal.h>

namespace cairn::cli {

class ShutdownSignals {
 public:
  ShutdownSignals();   // throws std::runtime_error if the pipe or the handlers cannot be set up
  ~ShutdownSignals();  // stops the watcher and restores the previous handlers
  ShutdownSignals(const ShutdownSignals&) = delete;
  ShutdownSignals& operator=(const ShutdownSignals&) = delete;

  // Called (on the watcher thread) when a signal arrives; at once if one already did.
  void OnSignal(std::function<void()> callback);
  void ClearCallback();  // before the object the callback refers to goes away
  const std::atomic<bool>& stop() const { return stop_; }
  int signal() const;  // the signal received, 0 if none

 private:
  void Watch();

  int pipe_[2] = {-1, -1};
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::function<void()> callback_;
  std::thread watcher_;
};

}  // namespace cairn::cli
