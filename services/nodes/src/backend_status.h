#pragma once
// The backend node's outgoing records: its status and its optimised poses.

#include <chrono>
#include <optional>
#include <string>

#include "cairn/dds/records.h"
#include "cairn/store/graph_service.h"

namespace cairn::nodes::internal {

// The current wall-clock time as a message stamp.
dds::Stamp NowStamp();

// ERROR after a store failure; WARN while the last problem (a rejection, a failed update) is
// younger than `warn_period`; else OK.
dds::Health HealthOf(bool store_failed,
                     std::optional<std::chrono::steady_clock::time_point> last_problem,
                     std::chrono::milliseconds warn_period,
                     std::chrono::steady_clock::time_point now);

// The status record of `status` (counters and acknowledged streams) with the given name, health
// and last error.
dds::NodeStatusRecord StatusRecord(const GraphServiceStatus& status, const std::string& name,
                                   dds::Health health, const std::string& last_error);

// Every pose of `poses` in the world frame, with its revision.
dds::OptimizedPosesRecord PosesRecord(const OptimizedPoses& poses);

}  // namespace cairn::nodes::internal
