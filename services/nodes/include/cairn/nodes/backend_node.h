#pragma once
// The backend node: subscribes to rt/cairn/keyframes and rt/cairn/constraints, hands every sample
// to the service core (store/graph_service.h: validation, durable storage before
// acknowledgement, incremental optimisation), and publishes rt/cairn/optimized_poses (reliable,
// transient-local, keep-last 1) after each update and rt/cairn/status (counters, acknowledged
// sequence numbers per stream, last error).
//
// A sample that fails conversion (dds/conversions.h: SampleError) or validation (GraphService) is
// counted as rejected and never applied; it never stops the node. A database failure (StoreError)
// makes the node report health ERROR and stop taking samples (nothing unacknowledged is lost: the
// producers' transient-local constraint history and the store let a restarted node continue).
//
// Per batch: every available keyframe is taken before the constraints (so that a constraint
// finds the keyframes announced before it), at most max_batch samples in all; then one Update
// (GraphService::SuggestedUpdateMode: local after odometry, full after a loop or a replay); then
// the poses when the graph revision changed, then the status. A subscriber that sees a status
// therefore already has (or is being sent) the poses of every sample that status counts.
//
// Status: the counters are the service's (a malformed sample is handed to the service as a
// rejected stand-in carrying its stream and sequence number, so that its number is used like any
// other rejected sample's: no false gap, acknowledgement moves past it); last_error is the latest
// problem of any kind (the conversion's message for a malformed sample); health is ERROR after a
// store failure, WARN within warn_period of a rejection or failed update, else OK.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "cairn/dds/records.h"
#include "cairn/nodes/node_config.h"
#include "cairn/store/graph_service.h"

namespace cairn::nodes {

struct BackendNodeOptions {
  NodeConfig node;
  std::string name = "backend";  // NodeStatus_.node_name
  GraphServiceOptions service;   // service.store_file: the SQLite store ("" = in memory)
  // Status is published after every batch of samples and at least this often.
  std::chrono::milliseconds status_period{500};
  // Health stays WARN this long after a rejected sample or a failed update.
  std::chrono::milliseconds warn_period{10000};
  // Samples taken per batch before an update runs (a burst is applied as one update).
  std::size_t max_batch = 256;
};

// The options in the configuration file `file` (node_config.h): the top-level keys and the
// "backend" section, all optional:
//   { "name": "backend", "store": "graph.db", "synchronous": "normal" | "full",
//     "status_period_ms": 500, "warn_period_ms": 10000, "max_batch": 256,
//     "store_poses_every": 100, "local_hops": 3, "local_max_vertices": 64,
//     "local_max_iterations": 10, "threads": 1, "function_tolerance": 1e-6 }
// (function_tolerance: the solver's relative cost decrease at convergence; unset: the objective's
// default, backend/optimizer.h).
// A relative store path is relative to the working directory. Throws InputError naming the file
// and the key.
BackendNodeOptions ReadBackendNodeOptions(const std::filesystem::path& file);

// What one SpinOnce did.
struct SpinReport {
  std::size_t samples = 0;    // taken from both topics (entries with data)
  std::size_t malformed = 0;  // of those, failed conversion (SampleError)
  std::size_t rejected = 0;   // of those, rejected (malformed or by the service)
  bool updated = false;       // an optimisation ran
  UpdateSummary update;
  std::int64_t published_revision = 0;  // the revision of the poses published (0: none)
  bool store_failed = false;            // the store has failed (now or earlier)
};

class BackendNode {
 public:
  // Creates the participant, topics, readers and writers, opens the store and replays it, and
  // publishes the replayed poses (so a late joiner sees them at once). Throws DdsError /
  // StoreError when that is impossible.
  explicit BackendNode(const BackendNodeOptions& options);
  ~BackendNode();
  BackendNode(const BackendNode&) = delete;
  BackendNode& operator=(const BackendNode&) = delete;

  // Waits up to `timeout` for samples, takes what is there (at most max_batch), applies it,
  // updates and publishes. Returns what it did. Never throws for bad samples, a failing store or
  // a failing update (they show in the status).
  SpinReport SpinOnce(std::chrono::milliseconds timeout);
  // SpinOnce until `stop` is set (checked at least every 100 ms) or Wake() is called, calling
  // `on_spin` (if set) after each; then a final status is published and the store checkpointed.
  void Run(const std::atomic<bool>& stop,
           const std::function<void(const SpinReport&)>& on_spin = {});
  // Wakes a Run() or SpinOnce() waiting on this node and makes Run() return (thread-safe; e.g.
  // from a signal watcher thread; not async-signal-safe).
  void Wake();

  GraphServiceStatus Status() const;
  // The status as last published.
  dds::NodeStatusRecord LastStatus() const;
  OptimizedPoses Poses() const;
  const GraphService& service() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::nodes
