#pragma once
// The graph store's schema (version 1): creating it in a new file, recognising it in an existing
// one, and the column lists the append and load statements share. Internal to the backend.
//
//   records          the journal: one row per stored record, id = insertion order,
//                    UNIQUE (stream, producer, sequence) detects duplicates
//   keyframes        record -> robot, keyframe, stamp, pose, cluster_summaries; UNIQUE (robot,
//                    keyframe)
//   constraints      record -> both ends, kind, fallback, T_from_to, information (36 entries)
//   streams          (stream, producer) -> last_sequence, records (kept by a trigger on
//                    records), duplicates
//   optimized_poses  (robot, keyframe) -> pose and the revision that wrote it
//   graph_state      one row: the latest revision of optimized_poses
//   cairn_schema     one row: the schema version; the file's application_id is kApplicationId
//
// Doubles are stored in columns without a declared type, each checked to hold a real: SQLite's
// REAL affinity stores a double without fraction as an integer, which turns -0.0 into +0.0; with
// no affinity the 8 bytes are stored as written.

#include <string>

#include "graph_store_sqlite.h"

namespace cairn::internal {

// PRAGMA application_id of a Cairn graph store ("CAIR").
constexpr int kApplicationId = 0x43414952;

// Pose columns, in this order: qw, qx, qy, qz, tx, ty, tz.
constexpr int kPoseColumns = 7;
std::string PoseColumnList(const std::string& table_prefix = "");
// Information columns info00 ... info55 (row, column), row-major.
constexpr int kInformationColumns = 36;
std::string InformationColumnList(const std::string& table_prefix = "");
// "?first, ?first+1, ..., ?first+count-1".
std::string Placeholders(int first, int count);

// Makes `db` a usable store: creates the schema in an empty database (unless read_only), or
// checks an existing one is a Cairn store of a version this build reads. Sets WAL mode and the
// synchronous level. Throws StoreError with a message a user can act on.
void OpenSchema(Database& db, const GraphStoreOptions& options);

}  // namespace cairn::internal
