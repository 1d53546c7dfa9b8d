#pragma once
// The durable graph store of the backend service: every accepted keyframe and constraint, the
// sequence-number bookkeeping of the streams they came from, and the latest optimised poses, in
// one SQLite database file (WAL journal), so that a restarted backend reloads its graph, ignores
// samples it has already applied, warm-starts from its last solution and republishes it.
//
// Durability contract
//  - AppendKeyframe / AppendConstraint / AppendBatch / StoreOptimizedPoses return only after their
//    transaction has committed. A record an Append call has returned for is in the database; one
//    it threw for is not (nor is any other record of the same batch).
//  - Synchronous::kNormal (the default; WAL + synchronous=NORMAL): a crash of the process,
//    SIGKILL included, loses nothing committed. A power loss or kernel crash may lose the last
//    commits before it (never corrupting the file or splitting a record).
//  - Synchronous::kFull (WAL + synchronous=FULL): the WAL is fsync'ed at every commit, so a
//    commit also survives a power loss (as far as the disk honours fsync). Slower: see
//    bench/graph_store_bench.cpp for the append rates of both.
//  - A batch is one transaction: all of its records are stored, or none. Use it at high rates
//    (the cost of a commit is per transaction, not per record).
//
// Streams and duplicates
//  Every record comes from a stream (keyframes or constraints of one producer, StreamKey) and
//  carries that stream's sequence number. A record whose (stream, sequence) is already stored is a
//  duplicate: it is reported (AppendStatus::kDuplicate, counted in StreamState::duplicates), not
//  stored again, and its contents are not compared with the stored one (the first one wins).
//  Keyframes are the stream of their own robot (producer = robot).
//
// Values are stored losslessly: every double is kept bit for bit (-0.0, subnormals and the
// quaternion's sign included), integers as 64-bit integers, the cluster summaries as a
// little-endian blob (store/src/graph_store_clusters.h).
//
// What the store checks: that every record is valid (graph/record_validation.h's Validate, with at
// most GraphStoreOptions::max_clusters cluster summaries), one keyframe per (robot, keyframe id).
// It does not check what the graph service adds (known constraint ends, no priors, non-zero
// information; graph_service.h).
//
// Errors: an invalid record throws InputError (graph/error.h) naming the store file, the record
// and the problem; a failure of the database (not a Cairn store, newer schema, missing or
// read-only directory, disk full, I/O error, locked too long) throws StoreError naming the file
// and the operation. The library never exits or aborts.
//
// Threads and processes: a GraphStore is one SQLite connection; use it from one thread at a time.
// Several connections (threads or processes) may open the same file: WAL readers see a consistent
// snapshot and never block the writer; writers take turns (waiting up to busy_timeout_ms). Do not
// carry an open GraphStore across fork().

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "cairn/graph/constraint.h"
#include "cairn/graph/error.h"
#include "cairn/graph/keyframe_records.h"
#include "cairn/graph/pose.h"

namespace cairn {

// A failure of the database itself (as opposed to an invalid record, an InputError): not bad
// input, so it is not an InputError.
// what() reads "graph store FILE: OPERATION: message".
class StoreError : public std::runtime_error {
 public:
  StoreError(std::filesystem::path file, std::string operation, const std::string& message,
             int sqlite_code = 0);
  const std::filesystem::path& file() const { return file_; }
  const std::string& operation() const { return operation_; }
  // What went wrong, without the file and operation (SQLite's message, or the store's).
  const std::string& message() const { return message_; }
  // The extended SQLite result code (SQLITE_FULL, SQLITE_NOTADB, ...), 0 when none applies.
  int sqlite_code() const { return sqlite_code_; }

 private:
  std::filesystem::path file_;
  std::string operation_;
  std::string message_;
  int sqlite_code_;
};

struct StreamState {
  SequenceNumber last_sequence = 0;  // the largest sequence number stored
  std::int64_t records = 0;          // records stored from the stream
  std::int64_t duplicates = 0;       // duplicates reported since the store was created
};

using GraphRecord = std::variant<KeyframeRecord, ConstraintRecord>;
StreamKey StreamOf(const GraphRecord& record);

// Everything in a store, read in one consistent snapshot.
struct GraphStoreContents {
  std::vector<GraphRecord> records;  // in insertion order (replay them in this order)
  std::map<StreamKey, StreamState> streams;
  OptimizedPoses optimized;
};

enum class AppendStatus : std::uint8_t { kStored, kDuplicate };

struct BatchResult {
  std::vector<AppendStatus> status;  // one per record of the batch, in its order
  std::size_t stored = 0;
  std::size_t duplicates = 0;
};

struct GraphStoreOptions {
  enum class Synchronous { kNormal, kFull };
  // See the durability contract above.
  Synchronous synchronous = Synchronous::kNormal;
  // Create the file (and its schema) when it does not exist. The directory is never created.
  bool create_if_missing = true;
  // Open for reading only (a reader beside a running writer, a report tool). Implies no creation.
  bool read_only = false;
  // How long a call waits for another connection's lock before it throws StoreError (SQLITE_BUSY).
  int busy_timeout_ms = 10000;
  // The most cluster summaries a keyframe may carry.
  std::size_t max_clusters = 4096;
};

class GraphStore {
 public:
  // The schema version this build writes and reads.
  static constexpr int kSchemaVersion = 1;

  // Opens (or creates) the store in `file`. Throws StoreError when the file is not a Cairn store
  // (or not an SQLite database), has a newer schema version, or cannot be opened or created (the
  // message says whether the directory is missing or not writable).
  explicit GraphStore(std::filesystem::path file, const GraphStoreOptions& options = {});
  ~GraphStore();  // closes like Close(), without throwing
  GraphStore(GraphStore&&) noexcept;
  GraphStore& operator=(GraphStore&&) noexcept;
  GraphStore(const GraphStore&) = delete;
  GraphStore& operator=(const GraphStore&) = delete;

  // Each appends one record in a transaction of its own. Returns kDuplicate (and stores nothing)
  // for a (stream, sequence) already stored. Throws InputError for an invalid record, StoreError
  // for a database failure; either way nothing is stored.
  AppendStatus AppendKeyframe(const KeyframeRecord& keyframe);
  AppendStatus AppendConstraint(const ConstraintRecord& constraint);
  // Appends the records in one transaction, in their order (a duplicate within the batch is
  // reported like any other). All-or-nothing: if any record is invalid, none is stored.
  BatchResult AppendBatch(const std::vector<GraphRecord>& records);

  // Stores the poses of an optimisation under `revision`, which must be larger than the stored
  // one (InputError otherwise). Poses of keyframes not listed keep their earlier values.
  void StoreOptimizedPoses(std::int64_t revision, const std::vector<OptimizedPose>& poses);

  // Reads everything, in one read transaction (consistent while another connection writes).
  GraphStoreContents Load() const;

  // Closes the database (checkpointing the WAL when this is the last connection). Throws
  // StoreError if SQLite reports a failure. Further calls other than Close() throw StoreError.
  void Close();

  const std::filesystem::path& file() const;

 private:
  struct Impl;
  Impl& Checked(const char* operation) const;  // throws StoreError once closed
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn
