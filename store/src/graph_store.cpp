// Opening and closing the graph store; the error type and small helpers of graph_store.h.

#include "cairn/store/graph_store.h"

#include <unistd.h>

#include <system_error>

#include "graph_store_impl.h"
#include "graph_store_schema.h"

namespace cairn {
namespace {

// Minimum SQLite: RETURNING (3.35); the schema's upsert in a trigger needs 3.24.
constexpr int kMinimumSqliteVersion = 3035000;

// Clear messages for what SQLite would only call "unable to open database file".
void CheckLocation(const std::filesystem::path& file, const GraphStoreOptions& options) {
  namespace fs = std::filesystem;
  const fs::path directory = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code error;
  const fs::file_status status = fs::status(directory, error);
  if (!fs::exists(status)) {
    throw StoreError(file, "open", "the directory " + directory.string() + " does not exist");
  }
  if (!fs::is_directory(status)) {
    throw StoreError(file, "open", directory.string() + " is not a directory");
  }
  const bool file_exists = fs::exists(fs::status(file, error));
  if (!file_exists && (options.read_only || !options.create_if_missing)) {
    throw StoreError(file, "open", "the file does not exist");
  }
  if (!options.read_only && ::access(directory.c_str(), W_OK) != 0) {
    throw StoreError(
        file, "open",
        "the directory " + directory.string() + " is not writable (the store " +
            (file_exists ? "needs its -wal and -shm files beside it" : "cannot be created") + ")");
  }
}

int OpenFlags(const GraphStoreOptions& options) {
  // NOMUTEX: a GraphStore is used from one thread at a time (graph_store.h).
  int flags = SQLITE_OPEN_NOMUTEX;
  if (options.read_only) return flags | SQLITE_OPEN_READONLY;
  flags |= SQLITE_OPEN_READWRITE;
  if (options.create_if_missing) flags |= SQLITE_OPEN_CREATE;
  return flags;
}

}  // namespace

StoreError::StoreError(std::filesystem::path file, std::string operation,
                       const std::string& message, int sqlite_code)
    : std::runtime_error("graph store " + file.string() + ": " + operation + ": " + message),
      file_(std::move(file)),
      operation_(std::move(operation)),
      message_(message),
      sqlite_code_(sqlite_code) {}

StreamKey StreamOf(const GraphRecord& record) {
  return std::visit([](const auto& r) { return StreamOf(r); }, record);
}

GraphStore::Impl::Impl(std::filesystem::path file, const GraphStoreOptions& o)
    : options(o), db((CheckLocation(file, o), file), OpenFlags(o)) {
  if (sqlite3_libversion_number() < kMinimumSqliteVersion) {
    throw StoreError(db.file(), "open",
                     std::string("SQLite ") + sqlite3_libversion() + " is too old (3.35 needed)");
  }
  const int code = sqlite3_busy_timeout(db.get(), options.busy_timeout_ms);
  if (code != SQLITE_OK) internal::ThrowSqlite(db.get(), db.file(), "set the busy timeout", code);
  internal::OpenSchema(db, options);
}

internal::Statement& GraphStore::Impl::Prepared(std::optional<internal::Statement>& slot,
                                                const char* name, const std::string& sql) {
  if (!slot) slot.emplace(db, sql, name);
  return *slot;
}

internal::Transaction GraphStore::Impl::BeginWrite() {
  // IMMEDIATE takes the write lock up front, so a busy database waits here (busy timeout), not
  // at COMMIT after the work is done.
  return internal::Transaction(db, Prepared(begin_immediate, "begin", "BEGIN IMMEDIATE"),
                               Prepared(commit, "commit", "COMMIT"),
                               Prepared(rollback, "roll back", "ROLLBACK"));
}

internal::Transaction GraphStore::Impl::BeginRead() {
  return internal::Transaction(db, Prepared(begin_deferred, "begin read", "BEGIN DEFERRED"),
                               Prepared(commit, "commit", "COMMIT"),
                               Prepared(rollback, "roll back", "ROLLBACK"));
}

GraphStore::GraphStore(std::filesystem::path file, const GraphStoreOptions& options)
    : impl_(std::make_unique<Impl>(std::move(file), options)) {}

GraphStore::~GraphStore() = default;  // Impl: statements finalised, then sqlite3_close_v2
GraphStore::GraphStore(GraphStore&&) noexcept = default;
GraphStore& GraphStore::operator=(GraphStore&&) noexcept = default;

void GraphStore::Close() {
  if (!impl_) return;
  Impl& impl = *impl_;
  for (auto* slot : {&impl.begin_immediate, &impl.begin_deferred, &impl.commit, &impl.rollback,
                     &impl.insert_record, &impl.count_duplicate, &impl.insert_keyframe,
                     &impl.insert_constraint, &impl.read_revision, &impl.write_revision,
                     &impl.upsert_pose, &impl.load_records, &impl.load_streams, &impl.load_poses}) {
    slot->reset();
  }
  impl.db.Close();
  impl_.reset();
}

const std::filesystem::path& GraphStore::file() const {
  static const std::filesystem::path kClosed;
  return impl_ ? impl_->db.file() : kClosed;
}

}  // namespace cairn
