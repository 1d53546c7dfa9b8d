// Appending records and optimised poses, each call one write transaction.

#include "cairn/store/graph_store.h"

#include "cairn/graph/record_validation.h"
#include "graph_store_clusters.h"
#include "graph_store_impl.h"
#include "graph_store_schema.h"

namespace cairn {
namespace {

using internal::Statement;
using internal::StatementUse;

// SQLITE_CONSTRAINT_UNIQUE: the keyframes table's UNIQUE (robot, keyframe).
constexpr int kUniqueViolation = SQLITE_CONSTRAINT_UNIQUE;

template <class Record>
std::string Context(const Record& record, const internal::RecordPosition& position) {
  if (position.count == 0) return "append " + Describe(record);
  return "append batch, record " + std::to_string(position.index + 1) + " of " +
         std::to_string(position.count) + ", " + Describe(record);
}

// Binds qw, qx, qy, qz, tx, ty, tz from parameter `first` on.
void BindPose(Statement& s, int first, const Pose3& pose) {
  s.BindDouble(first + 0, pose.rotation.w());
  s.BindDouble(first + 1, pose.rotation.x());
  s.BindDouble(first + 2, pose.rotation.y());
  s.BindDouble(first + 3, pose.rotation.z());
  s.BindDouble(first + 4, pose.translation.x());
  s.BindDouble(first + 5, pose.translation.y());
  s.BindDouble(first + 6, pose.translation.z());
}

// Runs `body`, prefixing context() (called only then) to a StoreError's operation.
template <class ContextFn, class Body>
auto WithContext(ContextFn&& context, Body&& body) {
  try {
    return body();
  } catch (const StoreError& e) {
    throw StoreError(e.file(), context() + ": " + e.operation(), e.message(), e.sqlite_code());
  }
}

}  // namespace

std::optional<std::int64_t> GraphStore::Impl::InsertJournal(StreamKind kind, RobotId producer,
                                                            SequenceNumber sequence) {
  StatementUse insert(Prepared(insert_record, "insert journal row",
                               "INSERT INTO records (stream, producer, sequence) "
                               "VALUES (?1, ?2, ?3) ON CONFLICT DO NOTHING RETURNING id"));
  insert->BindInt(1, static_cast<int>(kind));
  insert->BindInt(2, producer);
  insert->BindInt(3, sequence);
  if (insert->Step()) {
    const std::int64_t id = insert->ColumnInt(0);
    if (insert->Step()) throw StoreError(db.file(), insert->name(), "returned two rows");
    return id;
  }
  // (stream, producer, sequence) is stored: a duplicate. The stream row exists (the trigger made
  // it with the first record).
  StatementUse count(Prepared(count_duplicate, "count duplicate",
                              "UPDATE streams SET duplicates = duplicates + 1 "
                              "WHERE stream = ?1 AND producer = ?2"));
  count->BindInt(1, static_cast<int>(kind));
  count->BindInt(2, producer);
  count->Run();
  return std::nullopt;
}

AppendStatus GraphStore::Impl::AppendInTransaction(const KeyframeRecord& k,
                                                   const internal::RecordPosition& position) {
  if (const auto problem = Validate(k, options.max_clusters)) {
    throw InputError("graph store " + db.file().string() + ": " + Context(k, position) + ": " +
                     problem->ToString());
  }
  {
    const auto id = InsertJournal(StreamKind::kKeyframes, k.robot, k.sequence);
    if (!id) return AppendStatus::kDuplicate;
    StatementUse insert(Prepared(insert_keyframe, "insert keyframe",
                                 "INSERT INTO keyframes (record, robot, keyframe, stamp, " +
                                     internal::PoseColumnList() + ", cluster_summaries) VALUES (" +
                                     internal::Placeholders(1, 12) + ")"));
    insert->BindInt(1, *id);
    insert->BindInt(2, k.robot);
    insert->BindInt(3, k.keyframe);
    insert->BindDouble(4, k.stamp);
    BindPose(*insert, 5, k.T_world_keyframe);
    insert->BindBlob(12, internal::EncodeClusters(k.clusters));
    try {
      insert->Run();
    } catch (const StoreError& e) {
      if (e.sqlite_code() != kUniqueViolation) throw;
      throw InputError("graph store " + db.file().string() + ": " + Context(k, position) +
                       ": keyframe " + std::to_string(k.keyframe) + " of robot " +
                       std::to_string(k.robot) +
                       " is already stored (under another sequence number)");
    }
    return AppendStatus::kStored;
  }
}

AppendStatus GraphStore::Impl::AppendInTransaction(const ConstraintRecord& c,
                                                   const internal::RecordPosition& position) {
  if (const auto problem = Validate(c)) {
    throw InputError("graph store " + db.file().string() + ": " + Context(c, position) + ": " +
                     problem->ToString());
  }
  {
    const auto id = InsertJournal(StreamKind::kConstraints, c.producer, c.sequence);
    if (!id) return AppendStatus::kDuplicate;
    constexpr int kFirstPose = 8;
    constexpr int kFirstInformation = kFirstPose + internal::kPoseColumns;
    StatementUse insert(Prepared(
        insert_constraint, "insert constraint",
        "INSERT INTO constraints (record, from_robot, from_keyframe, to_robot, to_keyframe, kind, "
        "fallback, " +
            internal::PoseColumnList() + ", " + internal::InformationColumnList() + ") VALUES (" +
            internal::Placeholders(1, kFirstInformation + internal::kInformationColumns - 1) +
            ")"));
    insert->BindInt(1, *id);
    insert->BindInt(2, c.from.robot);
    insert->BindInt(3, c.from.keyframe);
    insert->BindInt(4, c.to.robot);
    insert->BindInt(5, c.to.keyframe);
    insert->BindInt(6, static_cast<int>(c.kind));
    insert->BindInt(7, c.fallback ? 1 : 0);
    BindPose(*insert, kFirstPose, c.T_from_to);
    for (int i = 0; i < internal::kInformationColumns; ++i) {
      insert->BindDouble(kFirstInformation + i, c.information(i / 6, i % 6));
    }
    insert->Run();
    return AppendStatus::kStored;
  }
}

GraphStore::Impl& GraphStore::Checked(const char* operation) const {
  if (!impl_) throw StoreError({}, operation, "the graph store is closed");
  return *impl_;
}

AppendStatus GraphStore::AppendKeyframe(const KeyframeRecord& keyframe) {
  Impl& impl = Checked("append keyframe");
  return WithContext([&] { return Context(keyframe, {}); },
                     [&] {
                       auto transaction = impl.BeginWrite();
                       const AppendStatus status = impl.AppendInTransaction(keyframe, {});
                       transaction.Commit();
                       return status;
                     });
}

AppendStatus GraphStore::AppendConstraint(const ConstraintRecord& constraint) {
  Impl& impl = Checked("append constraint");
  return WithContext([&] { return Context(constraint, {}); },
                     [&] {
                       auto transaction = impl.BeginWrite();
                       const AppendStatus status = impl.AppendInTransaction(constraint, {});
                       transaction.Commit();
                       return status;
                     });
}

BatchResult GraphStore::AppendBatch(const std::vector<GraphRecord>& records) {
  Impl& impl = Checked("append batch");
  const auto batch = [&] {
    return "append batch of " + std::to_string(records.size()) + " records";
  };
  BatchResult result;
  result.status.reserve(records.size());
  auto transaction = WithContext(batch, [&] { return impl.BeginWrite(); });
  for (std::size_t i = 0; i < records.size(); ++i) {
    const internal::RecordPosition position{i, records.size()};
    const AppendStatus status = std::visit(
        [&](const auto& record) {
          return WithContext([&] { return Context(record, position); },
                             [&] { return impl.AppendInTransaction(record, position); });
        },
        records[i]);
    result.status.push_back(status);
    ++(status == AppendStatus::kStored ? result.stored : result.duplicates);
  }
  WithContext(batch, [&] {
    transaction.Commit();
    return 0;
  });
  return result;
}

void GraphStore::StoreOptimizedPoses(std::int64_t revision,
                                     const std::vector<OptimizedPose>& poses) {
  Impl& impl = Checked("store optimized poses");
  const std::string context = "store optimized poses of revision " + std::to_string(revision);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (const auto problem = Validate(poses[i])) {
      throw InputError("graph store " + impl.db.file().string() + ": " + context + ": pose " +
                       std::to_string(i) + " (robot " + std::to_string(poses[i].robot) +
                       ", keyframe " + std::to_string(poses[i].keyframe) +
                       "): " + problem->ToString());
    }
  }
  WithContext(
      [&]() -> const std::string& { return context; },
      [&] {
        auto transaction = impl.BeginWrite();
        std::int64_t stored = 0;
        {
          StatementUse read(impl.Prepared(impl.read_revision, "read revision",
                                          "SELECT revision FROM graph_state"));
          if (!read->Step()) throw StoreError(impl.db.file(), read->name(), "graph_state is empty");
          stored = read->ColumnInt(0);
        }
        if (revision <= stored) {
          throw InputError("graph store " + impl.db.file().string() + ": " + context +
                           ": the store already holds revision " + std::to_string(stored) +
                           " (revisions must increase)");
        }
        {
          StatementUse upsert(impl.Prepared(
              impl.upsert_pose, "upsert optimized pose",
              "INSERT INTO optimized_poses (robot, keyframe, revision, " +
                  internal::PoseColumnList() + ") VALUES (" + internal::Placeholders(1, 10) +
                  ") ON CONFLICT (robot, keyframe) DO UPDATE SET revision = excluded.revision, "
                  "qw = excluded.qw, qx = excluded.qx, qy = excluded.qy, qz = excluded.qz, "
                  "tx = excluded.tx, ty = excluded.ty, tz = excluded.tz"));
          for (const OptimizedPose& pose : poses) {
            upsert->BindInt(1, pose.robot);
            upsert->BindInt(2, pose.keyframe);
            upsert->BindInt(3, revision);
            BindPose(*upsert, 4, pose.T_world_keyframe);
            upsert->Run();
            upsert->Reset();
          }
        }
        {
          StatementUse write(impl.Prepared(impl.write_revision, "write revision",
                                           "UPDATE graph_state SET revision = ?1"));
          write->BindInt(1, revision);
          write->Run();
        }
        transaction.Commit();
        return 0;
      });
}

}  // namespace cairn
