#include "cairn/dds/records.h"

#include <cmath>

namespace cairn::dds {

Stamp Stamp::FromSeconds(double seconds) {
  const double whole = std::floor(seconds);
  auto nanos = static_cast<std::int64_t>(std::llround((seconds - whole) * 1e9));
  auto sec = static_cast<std::int64_t>(whole);
  if (nanos >= 1000000000) {  // rounding carried into the next second
    nanos -= 1000000000;
    ++sec;
  }
  return Stamp{static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(nanos)};
}

const char* ToString(Health health) {
  switch (health) {
    case Health::kOk:
      return "ok";
    case Health::kWarn:
      return "warn";
    case Health::kError:
      return "error";
    case Health::kStale:
      return "stale";
  }
  return "unknown";
}

}  // namespace cairn::dds
