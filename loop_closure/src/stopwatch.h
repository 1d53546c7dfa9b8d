#pragma once
// Wall time of a step, for the detector's and the verification's timings (internal).
#include <chrono>

namespace cairn::internal {

inline double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace cairn::internal
