#pragma once
// RAII wrappers over the SQLite C API for the graph store: a connection, a prepared statement and
// a transaction. Every SQLite return code is checked; a failure throws StoreError naming the
// database file, the operation and SQLite's message. Internal to the backend.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <sqlite3.h>

#include "cairn/store/graph_store.h"

namespace cairn::internal {

// Throws StoreError for SQLite result `code`, with the connection's message when `db` is set.
[[noreturn]] void ThrowSqlite(sqlite3* db, const std::filesystem::path& file,
                              const std::string& operation, int code);

// An open connection (sqlite3*). Closed by Close() or the destructor.
class Database {
 public:
  // sqlite3_open_v2 with `flags`; throws StoreError (the handle is released on failure).
  Database(std::filesystem::path file, int flags);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  sqlite3* get() const { return db_; }
  const std::filesystem::path& file() const { return file_; }
  bool InTransaction() const { return db_ != nullptr && sqlite3_get_autocommit(db_) == 0; }

  // Runs SQL without results (schema, pragmas); throws StoreError naming `operation`.
  void Exec(const std::string& sql, const std::string& operation);
  // Closes; throws StoreError if SQLite refuses (statements must be finalised first).
  void Close();

 private:
  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
};

// A prepared statement (sqlite3_stmt*), reused: Bind...(), Step() until false, Reset().
// `name` is the operation errors report ("insert keyframe").
class Statement {
 public:
  Statement(Database& db, const std::string& sql, std::string name);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  const std::string& name() const { return name_; }
  const std::filesystem::path& file() const { return db_.file(); }

  // Parameters are 1-based, as in SQLite.
  void BindInt(int index, std::int64_t value);
  void BindDouble(int index, double value);
  void BindBlob(int index, const std::vector<std::uint8_t>& bytes);  // empty: NULL
  void BindNull(int index);

  // Steps once: true when a row is ready, false when the statement is done. Throws StoreError for
  // anything else; the caller may inspect the code with StoreError::sqlite_code().
  bool Step();
  // Steps a statement that returns no rows (throws StoreError if it returns one).
  void Run();
  // Resets the statement and clears its bindings, ready for the next use (never throws: the error
  // of a failed step was reported by Step()).
  void Reset() noexcept;

  // Columns are 0-based. Each checks the stored type and throws StoreError on a mismatch (a
  // database not written by this code), so a corrupt value is never read as a valid one.
  std::int64_t ColumnInt(int column) const;
  double ColumnDouble(int column) const;
  std::vector<std::uint8_t> ColumnBlob(int column) const;  // NULL: empty
  bool ColumnIsNull(int column) const;
  std::string ColumnText(int column) const;

 private:
  void CheckBind(int code, int index);
  [[noreturn]] void ThrowType(int column, const char* expected) const;

  Database& db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string name_;
};

// Resets a statement when the scope ends, whether it finished or threw.
class StatementUse {
 public:
  explicit StatementUse(Statement& s) : s_(s) {}
  ~StatementUse() { s_.Reset(); }
  StatementUse(const StatementUse&) = delete;
  StatementUse& operator=(const StatementUse&) = delete;
  Statement* operator->() { return &s_; }
  Statement& operator*() { return s_; }

 private:
  Statement& s_;
};

// BEGIN on construction; ROLLBACK on destruction unless Commit() succeeded. The statements are
// the store's prepared BEGIN / COMMIT / ROLLBACK.
class Transaction {
 public:
  Transaction(Database& db, Statement& begin, Statement& commit, Statement& rollback);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  void Commit();

 private:
  Database& db_;
  Statement& commit_;
  Statement& rollback_;
  bool done_ = false;
};

}  // namespace cairn::internal
