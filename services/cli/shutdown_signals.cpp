#include "cli/shutdown_signals.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace cairn::cli {
namespace {

// What the handler may touch: lock-free atomics and the pipe's write end.
std::atomic<int> g_signal{0};
std::atomic<int> g_pipe_write{-1};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

constexpr char kSignalByte = 's';
constexpr char kExitByte = 'x';

extern "C" void OnShutdownSignal(int signal_number) {
  const int saved_errno = errno;
  g_signal.store(signal_number);
  const int fd = g_pipe_write.load();
  if (fd >= 0) {
    const ssize_t ignored = ::write(fd, &kSignalByte, 1);  // full pipe: a wake-up is pending anyway
    (void)ignored;
  }
  errno = saved_errno;
}

}  // namespace

ShutdownSignals::ShutdownSignals() {
  if (::pipe2(pipe_, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot create the shutdown pipe: ") +
                             std::strerror(errno));
  g_signal = 0;
  g_pipe_write = pipe_[1];
  struct sigaction action {};
  action.sa_handler = OnShutdownSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  if (sigaction(SIGINT, &action, &previous_int_) != 0 ||
      sigaction(SIGTERM, &action, &previous_term_) != 0)
    throw std::runtime_error(std::string("cannot install the signal handlers: ") +
                             std::strerror(errno));
  watcher_ = std::thread([this] { Watch(); });
}

ShutdownSignals::~ShutdownSignals() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
  g_pipe_write = -1;
  const ssize_t ignored = ::write(pipe_[1], &kExitByte, 1);
  (void)ignored;
  watcher_.join();
  ::close(pipe_[0]);
  ::close(pipe_[1]);
}

int ShutdownSignals::signal() const { return g_signal.load(); }

void ShutdownSignals::Watch() {
  while (true) {
    char byte = 0;
    const ssize_t n = ::read(pipe_[0], &byte, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0 || byte == kExitByte) return;
    stop_ = true;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (callback_) callback_();
  }
}

void ShutdownSignals::OnSignal(std::function<void()> callback) {
  const std::lock_guard<std::mutex> lock(mutex_);
  callback_ = std::move(callback);
  if (stop_ && callback_) callback_();
}

void ShutdownSignals::ClearCallback() {
  const std::lock_guard<std::mutex> lock(mutex_);
  callback_ = nullptr;
}

}  // namespace cairn::cli
