#pragma once
// The graph store's connection and prepared statements, shared by graph_store*.cpp. Internal.

#include <memory>
#include <optional>
#include <string>

#include "cairn/store/graph_store.h"
#include "graph_store_sqlite.h"

namespace cairn {
namespace internal {

// Where a record is in its call, for error messages (built only when one is thrown).
struct RecordPosition {
  std::size_t index = 0;
  std::size_t count = 0;  // 0: a single append
};

}  // namespace internal

struct GraphStore::Impl {
  Impl(std::filesystem::path file, const GraphStoreOptions& options);

  // Prepared on first use: a read-only store never prepares the writing statements.
  internal::Statement& Prepared(std::optional<internal::Statement>& slot, const char* name,
                                const std::string& sql);

  internal::Transaction BeginWrite();
  internal::Transaction BeginRead();

  // Append one record inside the open write transaction.
  AppendStatus AppendInTransaction(const KeyframeRecord& keyframe,
                                   const internal::RecordPosition& position);
  AppendStatus AppendInTransaction(const ConstraintRecord& constraint,
                                   const internal::RecordPosition& position);
  // The journal row: its id, or nothing for a duplicate (counted in streams).
  std::optional<std::int64_t> InsertJournal(StreamKind kind, RobotId producer,
                                            SequenceNumber sequence);

  GraphStoreOptions options;
  internal::Database db;
  // Declared after `db`, so they are finalised before it closes.
  std::optional<internal::Statement> begin_immediate, begin_deferred, commit, rollback;
  std::optional<internal::Statement> insert_record, count_duplicate, insert_keyframe,
      insert_constraint, read_revision, write_revision, upsert_pose;
  std::optional<internal::Statement> load_records, load_streams, load_poses;
};

}  // namespace cairn
