#pragma once
// Wall-clock milliseconds for OdometryStageTimes. Internal.
#include <chrono>

namespace cairn::internal {

using StageClock = std::chrono::steady_clock;
inline double MillisecondsSince(StageClock::time_point start) {
  return std::chrono::duration<double, std::milli>(StageClock::now() - start).count();
}

}  // namespace cairn::internal
