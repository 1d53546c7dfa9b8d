// Reading the whole store back in one read transaction.

#include "cairn/store/graph_store.h"

#include <limits>
#include <utility>

#include "graph_store_clusters.h"
#include "graph_store_impl.h"
#include "graph_store_schema.h"

namespace cairn {
namespace {

using internal::Statement;
using internal::StatementUse;

// Reads consecutive columns of a row.
class Columns {
 public:
  explicit Columns(const Statement& s) : s_(s) {}
  std::int64_t Int() { return s_.ColumnInt(next_++); }
  double Double() { return s_.ColumnDouble(next_++); }
  std::vector<std::uint8_t> Blob() { return s_.ColumnBlob(next_++); }
  bool IsNull() const { return s_.ColumnIsNull(next_); }
  void Skip() { ++next_; }
  Pose3 Pose() {  // qw, qx, qy, qz, tx, ty, tz
    const double w = Double(), x = Double(), y = Double(), z = Double();
    Pose3 pose;
    pose.rotation = Eigen::Quaterniond(w, x, y, z);
    pose.translation.x() = Double();
    pose.translation.y() = Double();
    pose.translation.z() = Double();
    return pose;
  }

 private:
  const Statement& s_;
  int next_ = 0;
};

template <class Int>
Int Narrow(std::int64_t value, const Statement& s, const char* field) {
  if (value < std::numeric_limits<Int>::min() || value > std::numeric_limits<Int>::max()) {
    throw StoreError(s.file(), s.name(),
                     std::string(field) + " " + std::to_string(value) + " is out of range");
  }
  return static_cast<Int>(value);
}

std::string RecordsQuery() {
  return "SELECT r.id, r.stream, r.producer, r.sequence, "
         "k.record, k.robot, k.keyframe, k.stamp, " +
         internal::PoseColumnList("k.") +
         ", k.cluster_summaries, "
         "c.record, c.from_robot, c.from_keyframe, c.to_robot, c.to_keyframe, c.kind, "
         "c.fallback, " +
         internal::PoseColumnList("c.") + ", " + internal::InformationColumnList("c.") +
         " FROM records r LEFT JOIN keyframes k ON k.record = r.id "
         "LEFT JOIN constraints c ON c.record = r.id ORDER BY r.id";
}

// One row of RecordsQuery(). A journal row must have exactly the detail row of its stream: a
// partial record can only come from a file changed by something else, and is reported.
GraphRecord ReadRecord(const Statement& s, const std::filesystem::path& file) {
  Columns col(s);
  const std::int64_t id = col.Int();
  const std::int64_t stream = col.Int();
  const auto producer = Narrow<RobotId>(col.Int(), s, "producer");
  const SequenceNumber sequence = col.Int();
  const auto corrupt = [&](const std::string& what) {
    return StoreError(
        file, s.name(),
        "record " + std::to_string(id) + " " + what + " (the file was changed by something else)",
        SQLITE_CORRUPT);
  };
  const bool has_keyframe = !col.IsNull();
  if (stream == static_cast<int>(StreamKind::kKeyframes)) {
    if (!has_keyframe) throw corrupt("is a keyframe without its keyframe row");
    col.Skip();
    KeyframeRecord k;
    k.robot = Narrow<RobotId>(col.Int(), s, "robot");
    if (k.robot != producer) throw corrupt("is a keyframe of another robot's stream");
    k.keyframe = col.Int();
    k.sequence = sequence;
    k.stamp = col.Double();
    k.T_world_keyframe = col.Pose();
    auto clusters = internal::DecodeClusters(col.Blob());
    if (!clusters)
      throw corrupt("has a cluster-summary blob of a size that is not a whole number of clusters");
    k.clusters = std::move(*clusters);
    if (!s.ColumnIsNull(4 + 12)) throw corrupt("has both a keyframe and a constraint row");
    return k;
  }
  if (stream != static_cast<int>(StreamKind::kConstraints)) {
    throw corrupt("has unknown stream " + std::to_string(stream));
  }
  if (has_keyframe) throw corrupt("is a constraint with a keyframe row");
  for (int i = 0; i < 12; ++i) col.Skip();
  if (col.IsNull()) throw corrupt("is a constraint without its constraint row");
  col.Skip();
  ConstraintRecord c;
  c.producer = producer;
  c.sequence = sequence;
  c.from.robot = Narrow<RobotId>(col.Int(), s, "from_robot");
  c.from.keyframe = col.Int();
  c.to.robot = Narrow<RobotId>(col.Int(), s, "to_robot");
  c.to.keyframe = col.Int();
  c.kind = static_cast<ConstraintKind>(col.Int());  // CHECK (kind IN (0, 1, 2))
  c.fallback = col.Int() != 0;
  c.T_from_to = col.Pose();
  for (int i = 0; i < internal::kInformationColumns; ++i)
    c.information(i / 6, i % 6) = col.Double();
  return c;
}

}  // namespace

GraphStoreContents GraphStore::Load() const {
  Impl& impl = Checked("load");
  GraphStoreContents contents;
  auto transaction = impl.BeginRead();
  {
    StatementUse records(impl.Prepared(impl.load_records, "load records", RecordsQuery()));
    while (records->Step()) contents.records.push_back(ReadRecord(*records, impl.db.file()));
  }
  {
    StatementUse streams(
        impl.Prepared(impl.load_streams, "load streams",
                      "SELECT stream, producer, last_sequence, records, duplicates FROM streams"));
    while (streams->Step()) {
      Columns col(*streams);
      const std::int64_t kind = col.Int();
      if (kind != 0 && kind != 1) {
        throw StoreError(impl.db.file(), streams->name(), "unknown stream " + std::to_string(kind),
                         SQLITE_CORRUPT);
      }
      StreamKey key{static_cast<StreamKind>(kind),
                    Narrow<RobotId>(col.Int(), *streams, "producer")};
      StreamState& state = contents.streams[key];
      state.last_sequence = col.Int();
      state.records = col.Int();
      state.duplicates = col.Int();
    }
  }
  {
    StatementUse revision(
        impl.Prepared(impl.read_revision, "read revision", "SELECT revision FROM graph_state"));
    if (!revision->Step()) {
      throw StoreError(impl.db.file(), revision->name(), "graph_state is empty", SQLITE_CORRUPT);
    }
    contents.optimized.revision = revision->ColumnInt(0);
  }
  {
    StatementUse poses(impl.Prepared(impl.load_poses, "load optimized poses",
                                     "SELECT robot, keyframe, revision, " +
                                         internal::PoseColumnList() +
                                         " FROM optimized_poses ORDER BY robot, keyframe"));
    while (poses->Step()) {
      Columns col(*poses);
      OptimizedPose pose;
      pose.robot = Narrow<RobotId>(col.Int(), *poses, "robot");
      pose.keyframe = col.Int();
      pose.revision = col.Int();
      pose.T_world_keyframe = col.Pose();
      contents.optimized.poses.push_back(pose);
    }
  }
  transaction.Commit();
  return contents;
}

}  // namespace cairn
