#include "graph_store_sqlite.h"

#include <cstring>

namespace cairn::internal {

void ThrowSqlite(sqlite3* db, const std::filesystem::path& file, const std::string& operation,
                 int code) {
  std::string message = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(code);
  message += " (SQLite code " + std::to_string(code) + ")";
  // The operating system's reason explains a failed open or I/O ("Permission denied").
  const int primary = code & 0xff;
  if (db != nullptr && (primary == SQLITE_CANTOPEN || primary == SQLITE_IOERR ||
                        primary == SQLITE_READONLY || primary == SQLITE_FULL)) {
    if (const int os_error = sqlite3_system_errno(db); os_error != 0) {
      message += ": ";
      message += std::strerror(os_error);
    }
  }
  throw StoreError(file, operation, message, code);
}

Database::Database(std::filesystem::path file, int flags) : file_(std::move(file)) {
  const int code = sqlite3_open_v2(file_.c_str(), &db_, flags | SQLITE_OPEN_EXRESCODE, nullptr);
  if (code != SQLITE_OK) {
    try {
      ThrowSqlite(db_, file_, "open", code);
    } catch (...) {
      sqlite3_close_v2(db_);  // a failed open still allocates a handle; closing it cannot fail
      db_ = nullptr;
      throw;
    }
  }
}

Database::~Database() {
  // Close() reports errors; here there is no one to report to. sqlite3_close_v2 defers the close
  // until leftover statements are finalised, so nothing leaks.
  if (db_ != nullptr) sqlite3_close_v2(db_);
}

void Database::Exec(const std::string& sql, const std::string& operation) {
  char* error = nullptr;
  const int code = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error);
  if (code != SQLITE_OK) {
    std::string message = error != nullptr ? error : sqlite3_errstr(code);
    sqlite3_free(error);
    throw StoreError(file_, operation, message + " (SQLite code " + std::to_string(code) + ")",
                     code);
  }
}

void Database::Close() {
  if (db_ == nullptr) return;
  const int code = sqlite3_close(db_);
  if (code != SQLITE_OK) ThrowSqlite(db_, file_, "close", code);
  db_ = nullptr;
}

Statement::Statement(Database& db, const std::string& sql, std::string name)
    : db_(db), name_(std::move(name)) {
  const int code = sqlite3_prepare_v3(db_.get(), sql.c_str(), static_cast<int>(sql.size() + 1),
                                      SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr);
  if (code != SQLITE_OK) ThrowSqlite(db_.get(), db_.file(), "prepare " + name_, code);
  if (stmt_ == nullptr) {
    throw StoreError(db_.file(), "prepare " + name_, "the SQL holds no statement");
  }
}

Statement::~Statement() {
  // sqlite3_finalize returns the error of the statement's last step, reported there already.
  sqlite3_finalize(stmt_);
}

void Statement::CheckBind(int code, int index) {
  if (code != SQLITE_OK) {
    ThrowSqlite(db_.get(), db_.file(), name_ + ": bind parameter " + std::to_string(index), code);
  }
}

void Statement::BindInt(int index, std::int64_t value) {
  CheckBind(sqlite3_bind_int64(stmt_, index, value), index);
}

void Statement::BindDouble(int index, double value) {
  CheckBind(sqlite3_bind_double(stmt_, index, value), index);
}

void Statement::BindBlob(int index, const std::vector<std::uint8_t>& bytes) {
  if (bytes.empty()) {
    BindNull(index);
    return;
  }
  CheckBind(sqlite3_bind_blob64(stmt_, index, bytes.data(), bytes.size(), SQLITE_TRANSIENT), index);
}

void Statement::BindNull(int index) { CheckBind(sqlite3_bind_null(stmt_, index), index); }

bool Statement::Step() {
  const int code = sqlite3_step(stmt_);
  if (code == SQLITE_ROW) return true;
  if (code == SQLITE_DONE) return false;
  ThrowSqlite(db_.get(), db_.file(), name_, code);
}

void Statement::Run() {
  if (Step()) throw StoreError(db_.file(), name_, "returned a row where none was expected");
}

void Statement::Reset() noexcept {
  sqlite3_reset(stmt_);           // returns the last step's error, already reported by Step()
  sqlite3_clear_bindings(stmt_);  // always SQLITE_OK
}

void Statement::ThrowType(int column, const char* expected) const {
  static const char* const kTypeNames[] = {"?", "an integer", "a double", "text", "a blob", "NULL"};
  const char* name = sqlite3_column_name(stmt_, column);
  const int type = sqlite3_column_type(stmt_, column);
  throw StoreError(db_.file(), name_,
                   std::string("column ") + (name != nullptr ? name : "?") + " holds " +
                       kTypeNames[type >= 1 && type <= 5 ? type : 0] + " where the store writes " +
                       expected + " (the file was changed by something else)",
                   SQLITE_CORRUPT);
}

std::int64_t Statement::ColumnInt(int column) const {
  if (sqlite3_column_type(stmt_, column) != SQLITE_INTEGER) ThrowType(column, "an integer");
  return sqlite3_column_int64(stmt_, column);
}

double Statement::ColumnDouble(int column) const {
  if (sqlite3_column_type(stmt_, column) != SQLITE_FLOAT) ThrowType(column, "a double");
  return sqlite3_column_double(stmt_, column);
}

std::vector<std::uint8_t> Statement::ColumnBlob(int column) const {
  const int type = sqlite3_column_type(stmt_, column);
  if (type == SQLITE_NULL) return {};
  if (type != SQLITE_BLOB) ThrowType(column, "a blob");
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  if (data == nullptr && size > 0) {
    ThrowSqlite(db_.get(), db_.file(), name_ + ": read blob", sqlite3_errcode(db_.get()));
  }
  return std::vector<std::uint8_t>(data, data + size);
}

bool Statement::ColumnIsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

std::string Statement::ColumnText(int column) const {
  if (sqlite3_column_type(stmt_, column) != SQLITE_TEXT) ThrowType(column, "text");
  const auto* text = sqlite3_column_text(stmt_, column);
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

Transaction::Transaction(Database& db, Statement& begin, Statement& commit, Statement& rollback)
    : db_(db), commit_(commit), rollback_(rollback) {
  StatementUse use(begin);
  use->Run();
}

void Transaction::Commit() {
  StatementUse use(commit_);
  use->Run();
  done_ = true;
}

Transaction::~Transaction() {
  if (done_) return;
  // Some errors (SQLITE_FULL, SQLITE_IOERR, SQLITE_BUSY, SQLITE_NOMEM) may already have rolled the
  // transaction back; ROLLBACK then would fail. A failing ROLLBACK leaves the transaction open and
  // the next BEGIN reports it, so nothing is silently lost.
  if (!db_.InTransaction()) return;
  StatementUse use(rollback_);
  try {
    use->Run();
  } catch (const StoreError&) {
  }
}

}  // namespace cairn::internal
