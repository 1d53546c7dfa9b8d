#pragma once
// The backend service's core, without DDS: it takes keyframes and constraints from any number of
// robots, validates every sample, writes the accepted ones to the durable store before it
// acknowledges them, applies them to the incremental optimiser and keeps the optimised poses.
// The DDS backend node (services/) only converts messages to records and calls this class, so the
// rules below are tested without a network.
//
// Validation (a rejected sample is counted, its reason kept, and nothing of it is applied):
//  - sequence numbers >= 1;
//  - priors (kind kPrior) are rejected: the backend has no unary factors yet;
//  - the record is valid (graph/record_validation.h's Validate: finite numbers, unit quaternions,
//    a known kind, from != to, symmetric positive semi-definite information, at most
//    GraphServiceOptions::store.max_clusters cluster summaries with unique ids);
//  - information not zero;
//  - ends: a constraint needs at least one known end; an unknown end is created from the known one
//    and the measurement (the constraint's keyframe may arrive after it, on its own topic). A
//    keyframe announced after it was created keeps the estimate the graph already has.
//  - sequence numbers, per stream (graph_store.h: keyframes of one robot, constraints of one
//    producer): a number already received is a duplicate and ignored; a number beyond the next
//    one opens a gap, which is reported and closed when the missing numbers arrive late.
//
// Durability: with a store file, Submit returns kApplied only after the record is committed
// (GraphStore's contract), and the acknowledged sequence numbers in the status are those stored.
// Opening a service on an existing store replays its records in their order (the same rules, no
// second write), starts from the optimised poses stored with it, and continues.
//
// Vertices: keyframe (robot, id) pairs map to backend vertex ids in the order they are created,
// so a replay builds the same graph. Each robot's first keyframe (each connected component's
// first vertex) holds the gauge, as IncrementalOptimizer does.
//
// Not thread-safe: one thread calls it (the node's executor).

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cairn/backend/incremental_optimizer.h"
#include "cairn/store/graph_store.h"

namespace cairn {

struct GraphServiceOptions {
  IncrementalOptions incremental;
  // Durable storage; empty: in memory only (tests, batch replays).
  std::filesystem::path store_file;
  GraphStoreOptions store;
  // Optimised poses are written to the store every this many revisions (and by Checkpoint()); a
  // restart warm-starts from the last ones written. They are not needed for correctness.
  std::int64_t store_poses_every = 100;
};

enum class SampleVerdict : std::uint8_t { kApplied, kDuplicate, kRejected };
const char* ToString(SampleVerdict verdict);

struct SampleResult {
  SampleVerdict verdict = SampleVerdict::kApplied;
  std::string reason;           // why it was rejected ("" otherwise)
  std::int64_t gap_opened = 0;  // sequence numbers skipped by this sample (0: none)
  bool closed_gap = false;      // it was a late sample filling a gap
  bool created_vertex = false;  // a constraint created one of its ends
};

struct GraphServiceCounters {
  std::int64_t received = 0;
  std::int64_t applied = 0;
  std::int64_t rejected = 0;
  std::int64_t duplicates = 0;
  std::int64_t gaps = 0;             // sequence numbers skipped (missing), over all streams
  std::int64_t gaps_closed = 0;      // of those, arrived late
  std::int64_t replayed = 0;         // records replayed from the store at start
  std::int64_t replay_failures = 0;  // stored records that no longer applied (reported, skipped)
};

struct GraphServiceStatus {
  GraphServiceCounters counters;
  // Per stream, the largest sequence number up to which every sample has been handled: applied
  // (and stored, with a store), rejected or found a duplicate. Missing numbers hold it back.
  std::map<StreamKey, SequenceNumber> acknowledged;
  std::int64_t revision = 0;  // incremented by every Update that ran
  std::size_t keyframes = 0;
  std::size_t constraints = 0;
  std::string last_error;  // the last rejection or replay failure
};

class GraphService {
 public:
  // Opens the store (when options.store_file is set) and replays it. Throws StoreError when the
  // store cannot be opened.
  explicit GraphService(const GraphServiceOptions& options = {});
  ~GraphService();
  GraphService(const GraphService&) = delete;
  GraphService& operator=(const GraphService&) = delete;

  // Validates, stores and applies one sample (see the header comment). Never throws for a bad
  // sample; throws StoreError when the database fails (the sample is then not applied).
  SampleResult Submit(const KeyframeRecord& keyframe);
  SampleResult Submit(const ConstraintRecord& constraint);
  // Counts a sample that never became a record (a malformed message) as rejected, with `reason`,
  // and uses up its sequence number like any rejected sample's (so it opens no gap); a number
  // already received is a duplicate, a number < 1 is rejected without being tracked.
  SampleResult Reject(const StreamKey& stream, SequenceNumber sequence, const std::string& reason);

  // True when samples were applied since the last Update.
  bool HasPendingChanges() const;
  // The mode the next Update should use: kFull after a loop constraint, a replay or the first
  // keyframe; kLocal otherwise.
  UpdateMode SuggestedUpdateMode() const;
  // Re-optimises (mode: SuggestedUpdateMode() when absent) and increments the revision when
  // anything was solved.
  UpdateSummary Update(std::optional<UpdateMode> mode = std::nullopt);

  // Current estimates of every keyframe, ordered by (robot, keyframe), with the revision.
  OptimizedPoses Poses() const;
  // Writes the current poses to the store (no-op without one).
  void Checkpoint();

  GraphServiceStatus Status() const;
  // The graph with the current estimates, vertex ids as VertexOf gives them.
  PoseGraph3 Graph() const;
  // The backend vertex of a keyframe, if known.
  std::optional<VertexId> VertexOf(RobotId robot, VertexId keyframe) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn
