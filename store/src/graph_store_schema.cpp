#include "graph_store_schema.h"

#include <cstdio>

namespace cairn::internal {
namespace {

const char* const kPoseNames[kPoseColumns] = {"qw", "qx", "qy", "qz", "tx", "ty", "tz"};

std::string InformationName(int index) {
  return "info" + std::to_string(index / 6) + std::to_string(index % 6);
}

// A column holding a double, bit for bit (no affinity; see the header).
std::string RealColumn(const std::string& name) {
  return name + " CHECK (typeof(" + name + ") = 'real')";
}

std::string PoseColumnDefinitions() {
  std::string sql;
  for (const char* name : kPoseNames) sql += ",\n  " + RealColumn(name);
  return sql;
}

std::string SchemaSql() {
  std::string information;
  for (int i = 0; i < kInformationColumns; ++i) {
    information += ",\n  " + RealColumn(InformationName(i));
  }
  return R"sql(
CREATE TABLE cairn_schema (
  version INTEGER NOT NULL,
  created_by TEXT NOT NULL
);
CREATE TABLE records (
  id INTEGER PRIMARY KEY,
  stream INTEGER NOT NULL CHECK (stream IN (0, 1)),
  producer INTEGER NOT NULL,
  sequence INTEGER NOT NULL,
  UNIQUE (stream, producer, sequence)
);
CREATE TABLE keyframes (
  record INTEGER PRIMARY KEY REFERENCES records (id),
  robot INTEGER NOT NULL,
  keyframe INTEGER NOT NULL,
  )sql" + RealColumn("stamp") +
         PoseColumnDefinitions() + R"sql(,
  cluster_summaries BLOB,
  UNIQUE (robot, keyframe)
);
CREATE TABLE constraints (
  record INTEGER PRIMARY KEY REFERENCES records (id),
  from_robot INTEGER NOT NULL,
  from_keyframe INTEGER NOT NULL,
  to_robot INTEGER NOT NULL,
  to_keyframe INTEGER NOT NULL,
  kind INTEGER NOT NULL CHECK (kind IN (0, 1, 2)),
  fallback INTEGER NOT NULL CHECK (fallback IN (0, 1)))sql" +
         PoseColumnDefinitions() + information + R"sql(
);
CREATE TABLE streams (
  stream INTEGER NOT NULL,
  producer INTEGER NOT NULL,
  last_sequence INTEGER NOT NULL,
  records INTEGER NOT NULL,
  duplicates INTEGER NOT NULL,
  PRIMARY KEY (stream, producer)
) WITHOUT ROWID;
CREATE TRIGGER records_count_in_stream AFTER INSERT ON records BEGIN
  INSERT INTO streams (stream, producer, last_sequence, records, duplicates)
    VALUES (NEW.stream, NEW.producer, NEW.sequence, 1, 0)
    ON CONFLICT (stream, producer) DO UPDATE SET
      last_sequence = max(last_sequence, excluded.last_sequence), records = records + 1;
END;
CREATE TABLE optimized_poses (
  robot INTEGER NOT NULL,
  keyframe INTEGER NOT NULL,
  revision INTEGER NOT NULL)sql" +
         PoseColumnDefinitions() + R"sql(,
  PRIMARY KEY (robot, keyframe)
) WITHOUT ROWID;
CREATE TABLE graph_state (
  id INTEGER PRIMARY KEY CHECK (id = 0),
  revision INTEGER NOT NULL
);
INSERT INTO graph_state (id, revision) VALUES (0, 0);
)sql";
}

struct FileIdentity {
  std::int64_t application_id = 0;
  std::int64_t schema_objects = 0;
};

// Reads what identifies the file; a file that is not an SQLite database fails here.
FileIdentity Identify(Database& db) {
  FileIdentity identity;
  try {
    Statement app(db, "PRAGMA application_id", "read the application id");
    StatementUse a(app);
    if (a->Step()) identity.application_id = a->ColumnInt(0);
    Statement objects(db, "SELECT count(*) FROM sqlite_schema", "count schema objects");
    StatementUse o(objects);
    if (o->Step()) identity.schema_objects = o->ColumnInt(0);
  } catch (const StoreError& e) {
    if ((e.sqlite_code() & 0xff) == SQLITE_NOTADB) {
      throw StoreError(db.file(), "open",
                       "the file is not a Cairn graph store (it is not an SQLite database)",
                       e.sqlite_code());
    }
    throw;
  }
  return identity;
}

std::string Hex(std::int64_t value) {
  char text[32];
  std::snprintf(text, sizeof(text), "0x%08llx", static_cast<unsigned long long>(value));
  return text;
}

void CheckIsCairnStore(Database& db, const FileIdentity& identity) {
  if (identity.application_id != kApplicationId) {
    throw StoreError(db.file(), "open",
                     "the file is an SQLite database of something else, not a Cairn graph store "
                     "(application_id " +
                         Hex(identity.application_id) + ", expected " + Hex(kApplicationId) + "; " +
                         std::to_string(identity.schema_objects) + " schema objects)");
  }
  std::int64_t version = 0;
  try {
    Statement read(db, "SELECT version FROM cairn_schema", "read the schema version");
    StatementUse r(read);
    if (!r->Step()) throw StoreError(db.file(), "open", "the schema version table is empty");
    version = r->ColumnInt(0);
  } catch (const StoreError& e) {
    throw StoreError(db.file(), "open",
                     "the Cairn graph store has no readable schema version (" + e.message() + ")",
                     e.sqlite_code());
  }
  if (version > GraphStore::kSchemaVersion) {
    throw StoreError(db.file(), "open",
                     "the store has schema version " + std::to_string(version) +
                         ", newer than this build reads (" +
                         std::to_string(GraphStore::kSchemaVersion) +
                         "); open it with a newer Cairn");
  }
  if (version < 1) {
    throw StoreError(db.file(), "open",
                     "the store has an invalid schema version " + std::to_string(version));
  }
}

void SetJournal(Database& db, const GraphStoreOptions& options) {
  {
    Statement wal(db, "PRAGMA journal_mode = WAL", "set WAL journal mode");
    StatementUse w(wal);
    const std::string mode = w->Step() ? w->ColumnText(0) : std::string();
    if (mode != "wal") {
      throw StoreError(db.file(), "set WAL journal mode",
                       "SQLite kept journal mode '" + mode +
                           "' (the file system may not support WAL's shared memory)");
    }
  }
  db.Exec(options.synchronous == GraphStoreOptions::Synchronous::kFull
              ? "PRAGMA synchronous = FULL"
              : "PRAGMA synchronous = NORMAL",
          "set the synchronous level");
}

}  // namespace

std::string PoseColumnList(const std::string& table_prefix) {
  std::string list;
  for (int i = 0; i < kPoseColumns; ++i) {
    list += (i ? ", " : "") + table_prefix + kPoseNames[i];
  }
  return list;
}

std::string InformationColumnList(const std::string& table_prefix) {
  std::string list;
  for (int i = 0; i < kInformationColumns; ++i) {
    list += (i ? ", " : "") + table_prefix + InformationName(i);
  }
  return list;
}

std::string Placeholders(int first, int count) {
  std::string list;
  for (int i = 0; i < count; ++i) list += (i ? ", ?" : "?") + std::to_string(first + i);
  return list;
}

void OpenSchema(Database& db, const GraphStoreOptions& options) {
  const bool writable = !options.read_only;
  const FileIdentity identity = Identify(db);
  const bool empty = identity.application_id == 0 && identity.schema_objects == 0;
  if (empty && !writable) {
    throw StoreError(db.file(), "open", "the file is empty, not a Cairn graph store");
  }
  // Recognise the file before changing it: a foreign database keeps its journal mode.
  if (!empty) CheckIsCairnStore(db, identity);
  if (writable) {
    db.Exec("PRAGMA foreign_keys = ON", "enable foreign keys");
    SetJournal(db, options);
  }
  if (!empty) return;

  // Create the schema, unless another connection did so since Identify() (IMMEDIATE serialises).
  Statement begin(db, "BEGIN IMMEDIATE", "begin schema creation");
  Statement commit(db, "COMMIT", "commit schema creation");
  Statement rollback(db, "ROLLBACK", "roll back schema creation");
  Transaction transaction(db, begin, commit, rollback);
  const FileIdentity now = Identify(db);
  if (now.application_id != 0 || now.schema_objects != 0) {
    CheckIsCairnStore(db, now);
    return;
  }
  db.Exec(SchemaSql(), "create the schema");
  db.Exec("PRAGMA application_id = " + std::to_string(kApplicationId), "set the application id");
  db.Exec("INSERT INTO cairn_schema (version, created_by) VALUES (" +
              std::to_string(GraphStore::kSchemaVersion) + ", 'cairn graph store')",
          "write the schema version");
  transaction.Commit();
}

}  // namespace cairn::internal
