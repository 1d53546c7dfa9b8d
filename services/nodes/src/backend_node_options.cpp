// ReadBackendNodeOptions (backend_node.h).

#include <limits>

#include "cairn/nodes/backend_node.h"
#include "config_json.h"

namespace cairn::nodes {

BackendNodeOptions ReadBackendNodeOptions(const std::filesystem::path& file) {
  BackendNodeOptions options;
  options.node = ReadNodeConfig(file);
  const internal::ConfigSection top(internal::LoadConfigJson(file), file, "");
  const internal::ConfigSection backend = top.Section("backend");
  backend.RejectUnknownKeys({"name", "store", "synchronous", "status_period_ms", "warn_period_ms",
                             "max_batch", "store_poses_every", "local_hops", "local_max_vertices",
                             "local_max_iterations", "threads", "function_tolerance"});
  constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
  backend.Read("name", options.name);
  std::string store;
  backend.Read("store", store);
  options.service.store_file = store;
  std::string synchronous = "normal";
  backend.Read("synchronous", synchronous);
  if (synchronous == "normal") {
    options.service.store.synchronous = GraphStoreOptions::Synchronous::kNormal;
  } else if (synchronous == "full") {
    options.service.store.synchronous = GraphStoreOptions::Synchronous::kFull;
  } else {
    backend.Fail("synchronous", "must be \"normal\" or \"full\", not \"" + synchronous + "\"");
  }
  std::int64_t ms = options.status_period.count();
  backend.Read("status_period_ms", ms, 1, 3600 * 1000);
  options.status_period = std::chrono::milliseconds(ms);
  ms = options.warn_period.count();
  backend.Read("warn_period_ms", ms, 0, std::numeric_limits<std::int64_t>::max() / 1000000);
  options.warn_period = std::chrono::milliseconds(ms);
  backend.ReadInt("max_batch", options.max_batch, 1, 1 << 20);
  backend.Read("store_poses_every", options.service.store_poses_every, 1,
               std::numeric_limits<std::int64_t>::max());
  IncrementalOptions& incremental = options.service.incremental;
  backend.ReadInt("local_hops", incremental.local_hops, 0, kIntMax);
  backend.ReadInt("local_max_vertices", incremental.local_max_vertices, 1, kIntMax);
  backend.ReadInt("local_max_iterations", incremental.local_max_iterations, 1, kIntMax);
  backend.ReadInt("threads", incremental.solver.num_threads, 1, 256);
  if (backend.Has("function_tolerance")) {
    double tolerance = 0.0;
    backend.Read("function_tolerance", tolerance);
    if (!(tolerance > 0.0 && tolerance < 1.0))
      backend.Fail("function_tolerance", "must be in (0, 1)");
    incremental.solver.function_tolerance = tolerance;
  }
  return options;
}

}  // namespace cairn::nodes
