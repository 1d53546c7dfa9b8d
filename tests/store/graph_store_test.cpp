// The durable graph store (store/graph_store.h): bit-exact round trips, duplicates, batch
// atomicity, bad files, a SIGKILL mid-run, and a reader beside a writer.

#include "cairn/store/graph_store.h"

#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace cairn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A fresh directory under the test's temporary directory, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::path(::testing::TempDir()) /
            ("cairn_graph_store_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

std::uint64_t Bits(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  return bits;
}

// "" when every field of the two records is identical (doubles bit for bit), else what differs.
std::string PoseDifference(const Pose3& a, const Pose3& b, const char* field) {
  for (int i = 0; i < 4; ++i) {
    if (Bits(a.rotation.coeffs()[i]) != Bits(b.rotation.coeffs()[i])) {
      return std::string(field) + ".rotation[" + std::to_string(i) + "]";
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (Bits(a.translation[i]) != Bits(b.translation[i])) {
      return std::string(field) + ".translation[" + std::to_string(i) + "]";
    }
  }
  return {};
}

std::string Difference(const GraphRecord& a, const GraphRecord& b) {
  if (a.index() != b.index()) return "record type";
  if (const auto* ka = std::get_if<KeyframeRecord>(&a)) {
    const auto& kb = std::get<KeyframeRecord>(b);
    if (ka->robot != kb.robot) return "robot";
    if (ka->keyframe != kb.keyframe) return "keyframe";
    if (ka->sequence != kb.sequence) return "sequence";
    if (Bits(ka->stamp) != Bits(kb.stamp)) return "stamp";
    if (ka->clusters.size() != kb.clusters.size()) return "clusters";
    for (std::size_t j = 0; j < ka->clusters.size(); ++j) {
      const ClusterSummary &x = ka->clusters[j], &y = kb.clusters[j];
      if (x.id != y.id || x.keypoint_count != y.keypoint_count) return "cluster ids or counts";
      for (int d = 0; d < 3; ++d) {
        if (Bits(x.centroid[d]) != Bits(y.centroid[d]) || Bits(x.extent[d]) != Bits(y.extent[d]))
          return "cluster " + std::to_string(j) + " geometry";
      }
    }
    return PoseDifference(ka->T_world_keyframe, kb.T_world_keyframe, "T_world_keyframe");
  }
  const auto& ca = std::get<ConstraintRecord>(a);
  const auto& cb = std::get<ConstraintRecord>(b);
  if (ca.from != cb.from) return "from";
  if (ca.to != cb.to) return "to";
  if (ca.kind != cb.kind) return "kind";
  if (ca.producer != cb.producer) return "producer";
  if (ca.sequence != cb.sequence) return "sequence";
  if (ca.fallback != cb.fallback) return "fallback";
  for (int i = 0; i < 36; ++i) {
    if (Bits(ca.information(i / 6, i % 6)) != Bits(cb.information(i / 6, i % 6))) {
      return "information(" + std::to_string(i / 6) + ", " + std::to_string(i % 6) + ")";
    }
  }
  return PoseDifference(ca.T_from_to, cb.T_from_to, "T_from_to");
}

Pose3 PoseFromIndex(std::int64_t i) {
  const double a = 0.001 * static_cast<double>(i);
  return Pose3::FromRotationVector(Eigen::Vector3d(std::sin(a), 0.3 * std::cos(3 * a), 0.1 * a),
                                   Eigen::Vector3d(a, -2.0 * a, 1.0 / (1.0 + a)));
}

// Record i of a deterministic stream: even i a keyframe of robot 1 (id and sequence i / 2), odd i
// a constraint produced by robot 1 (sequence i / 2) between consecutive keyframes (a prior, every
// third kind, on keyframe i / 2 alone).
GraphRecord MakeRecord(std::int64_t i) {
  if (i % 2 == 0) {
    KeyframeRecord k;
    k.robot = 1;
    k.keyframe = i / 2;
    k.sequence = i / 2;
    k.stamp = 1.7e9 + 0.0333333 * static_cast<double>(i);
    k.T_world_keyframe = PoseFromIndex(i);
    k.clusters.resize(static_cast<std::size_t>(i % 7));
    for (std::size_t j = 0; j < k.clusters.size(); ++j) {
      ClusterSummary& c = k.clusters[j];
      c.id = static_cast<std::uint32_t>(i + static_cast<std::int64_t>(j));
      c.keypoint_count = static_cast<std::uint32_t>(3 * j + 1);
      c.centroid = PoseFromIndex(i + static_cast<std::int64_t>(j)).translation;
      c.extent = c.centroid.cwiseAbs() / 3.0;
    }
    return k;
  }
  ConstraintRecord c;
  c.from = {1, i / 2};
  c.kind = static_cast<ConstraintKind>(i % 3);
  c.to = c.kind == ConstraintKind::kPrior ? c.from : KeyframeKey{1, i / 2 + 1};
  c.T_from_to = PoseFromIndex(i * 7);
  for (int r = 0; r < 6; ++r) {
    for (int col = 0; col < 6; ++col) {
      c.information(r, col) = r == col ? 100.0 + static_cast<double>(i) : 1.0 / (3.0 + r + col + i);
    }
  }
  c.producer = 1;
  c.sequence = i / 2;
  c.fallback = i % 5 == 0;
  return c;
}

AppendStatus AppendOne(GraphStore& store, const GraphRecord& record) {
  if (const auto* k = std::get_if<KeyframeRecord>(&record)) return store.AppendKeyframe(*k);
  return store.AppendConstraint(std::get<ConstraintRecord>(record));
}

// Records with the extreme values each field can take.
std::vector<GraphRecord> ExtremeRecords() {
  std::vector<GraphRecord> records;
  const double subnormal = std::numeric_limits<double>::denorm_min();
  KeyframeRecord k;
  k.robot = std::numeric_limits<RobotId>::min();
  k.keyframe = std::numeric_limits<VertexId>::max();
  k.sequence = std::numeric_limits<SequenceNumber>::min();
  k.stamp = -0.0;
  k.T_world_keyframe.rotation = Eigen::Quaterniond(-1.0, -0.0, 0.0, -0.0);
  k.T_world_keyframe.translation = Eigen::Vector3d(subnormal, -1e308, 0.1);
  ClusterSummary extreme;
  extreme.id = std::numeric_limits<std::uint32_t>::max();
  extreme.keypoint_count = 0x01020304u;
  extreme.centroid = Eigen::Vector3d(-0.0, subnormal, -1e308);
  extreme.extent = Eigen::Vector3d(0.0, subnormal, 1e308);
  k.clusters = {extreme, ClusterSummary{}};
  records.push_back(k);

  k = KeyframeRecord();
  k.robot = std::numeric_limits<RobotId>::max();
  k.keyframe = std::numeric_limits<VertexId>::min();
  k.sequence = std::numeric_limits<SequenceNumber>::max();
  k.stamp = 1765627200.123456789;
  k.T_world_keyframe = PoseFromIndex(12345);  // an ordinary rotation, irrational components
  records.push_back(k);                       // no cluster summaries

  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(-1e6, 1e6);
  for (int kind = 0; kind < 3; ++kind) {
    ConstraintRecord c;
    c.from = {-5 + kind, std::numeric_limits<VertexId>::min() + kind};
    c.to = {std::numeric_limits<RobotId>::max() - kind,
            std::numeric_limits<VertexId>::max() - kind};
    c.kind = static_cast<ConstraintKind>(kind);
    if (c.kind == ConstraintKind::kPrior) c.to = c.from;
    c.T_from_to.rotation = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized());
    c.T_from_to.translation = Eigen::Vector3d(uniform(random), -0.0, subnormal);
    // Symmetric and positive semi-definite (a valid record): random off-diagonal entries among
    // rows 1-4 under a dominant diagonal; rows 0 and 5 only their extreme diagonal entries.
    c.information.setZero();
    for (int r = 1; r < 5; ++r)
      for (int col = r + 1; col < 5; ++col)
        c.information(r, col) = c.information(col, r) = uniform(random);
    for (int r = 1; r < 5; ++r) c.information(r, r) = 4e6 + std::abs(uniform(random));
    c.information(0, 0) = -0.0;
    c.information(0, 4) = c.information(4, 0) = -0.0;
    c.information(5, 5) = 1e-310;                     // subnormal
    c.information(2, 3) = c.information(3, 2) = 1.0;  // integral: stored as a real all the same
    c.producer = std::numeric_limits<RobotId>::min() + kind;
    c.sequence = std::numeric_limits<SequenceNumber>::max() - kind;
    c.fallback = kind == 1;
    records.push_back(c);
  }
  return records;
}

TEST(GraphStore, RoundTripsEveryFieldBitExact) {
  TempDir dir;
  const auto records = ExtremeRecords();
  OptimizedPose p1{
      std::numeric_limits<RobotId>::min(), std::numeric_limits<VertexId>::max(),
      Pose3(Eigen::Quaterniond(0.0, -0.0, 1.0, -0.0), Eigen::Vector3d(-0.0, 5e-324, 1e300)), 0};
  OptimizedPose p2{3, -4, PoseFromIndex(99), 0};
  {
    GraphStore store(dir / "graph.db");
    for (const auto& record : records) EXPECT_EQ(AppendOne(store, record), AppendStatus::kStored);
    store.StoreOptimizedPoses(7, {p1, p2});
  }
  GraphStore store(dir / "graph.db");
  const GraphStoreContents contents = store.Load();
  ASSERT_EQ(contents.records.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(Difference(contents.records[i], records[i]), "") << "record " << i;
  }
  EXPECT_EQ(contents.optimized.revision, 7);
  ASSERT_EQ(contents.optimized.poses.size(), 2u);  // ordered by (robot, keyframe)
  EXPECT_EQ(contents.optimized.poses[0].robot, p1.robot);
  EXPECT_EQ(contents.optimized.poses[0].keyframe, p1.keyframe);
  EXPECT_EQ(contents.optimized.poses[0].revision, 7);
  EXPECT_EQ(PoseDifference(contents.optimized.poses[0].T_world_keyframe, p1.T_world_keyframe, "p1"),
            "");
  EXPECT_EQ(PoseDifference(contents.optimized.poses[1].T_world_keyframe, p2.T_world_keyframe, "p2"),
            "");
  // Streams: one per robot for the two keyframes, one per producer for the constraints.
  EXPECT_EQ(contents.streams.size(), 5u);
  const StreamState& first =
      contents.streams.at({StreamKind::kKeyframes, std::numeric_limits<RobotId>::min()});
  EXPECT_EQ(first.records, 1);
  EXPECT_EQ(first.last_sequence, std::numeric_limits<SequenceNumber>::min());
}

TEST(GraphStore, ReopensAfterCloseAndKeepsInsertionOrderAcrossSessions) {
  TempDir dir;
  const fs::path file = dir / "graph.db";
  {
    GraphStore store(file);
    for (int i = 0; i < 10; ++i) ASSERT_EQ(AppendOne(store, MakeRecord(i)), AppendStatus::kStored);
    store.Close();
    store.Close();  // a second Close does nothing
    EXPECT_THROW(store.Load(), StoreError);
    EXPECT_THROW(static_cast<void>(store.AppendKeyframe(KeyframeRecord())), StoreError);
  }
  for (int session = 1; session < 4; ++session) {
    GraphStore store(file);
    const auto before = store.Load();
    ASSERT_EQ(before.records.size(), static_cast<std::size_t>(10 * session));
    std::vector<GraphRecord> batch;
    for (int i = 10 * session; i < 10 * session + 10; ++i) batch.push_back(MakeRecord(i));
    const BatchResult result = store.AppendBatch(batch);
    EXPECT_EQ(result.stored, 10u);
    EXPECT_EQ(result.duplicates, 0u);
  }
  GraphStore store(file, GraphStoreOptions{GraphStoreOptions::Synchronous::kFull});
  const auto contents = store.Load();
  ASSERT_EQ(contents.records.size(), 40u);
  for (int i = 0; i < 40; ++i) {
    ASSERT_EQ(Difference(contents.records[static_cast<std::size_t>(i)], MakeRecord(i)), "")
        << "record " << i;
  }
  ASSERT_EQ(contents.streams.size(), 2u);
  const StreamState& keyframes = contents.streams.at({StreamKind::kKeyframes, 1});
  EXPECT_EQ(keyframes.records, 20);
  EXPECT_EQ(keyframes.last_sequence, 19);
  EXPECT_EQ(contents.streams.at({StreamKind::kConstraints, 1}).last_sequence, 19);
  EXPECT_EQ(contents.optimized.revision, 0);
  EXPECT_TRUE(contents.optimized.poses.empty());
}

TEST(GraphStore, DuplicatesAreReportedCountedAndNotStored) {
  TempDir dir;
  const fs::path file = dir / "graph.db";
  {
    GraphStore store(file);
    for (int i = 0; i < 6; ++i) ASSERT_EQ(AppendOne(store, MakeRecord(i)), AppendStatus::kStored);
    // Same stream and sequence, different contents: still a duplicate (the first one wins).
    auto again = std::get<ConstraintRecord>(MakeRecord(3));
    again.T_from_to.translation.x() += 1.0;
    EXPECT_EQ(store.AppendConstraint(again), AppendStatus::kDuplicate);
    EXPECT_EQ(store.AppendKeyframe(std::get<KeyframeRecord>(MakeRecord(4))),
              AppendStatus::kDuplicate);
    // A batch: a new record, a duplicate of a stored one, the new record again.
    const BatchResult result = store.AppendBatch({MakeRecord(6), MakeRecord(0), MakeRecord(6)});
    EXPECT_EQ(result.status,
              (std::vector<AppendStatus>{AppendStatus::kStored, AppendStatus::kDuplicate,
                                         AppendStatus::kDuplicate}));
    EXPECT_EQ(result.stored, 1u);
    EXPECT_EQ(result.duplicates, 2u);
    // The same sequence number on another stream is not a duplicate.
    auto other = std::get<ConstraintRecord>(MakeRecord(3));
    other.producer = 2;
    EXPECT_EQ(store.AppendConstraint(other), AppendStatus::kStored);
  }
  GraphStore store(file);
  const auto contents = store.Load();
  ASSERT_EQ(contents.records.size(), 8u);
  EXPECT_EQ(Difference(contents.records[3], MakeRecord(3)), "");
  const StreamState& keyframes = contents.streams.at({StreamKind::kKeyframes, 1});
  EXPECT_EQ(keyframes.records, 4);
  EXPECT_EQ(keyframes.duplicates, 3);
  EXPECT_EQ(keyframes.last_sequence, 3);
  const StreamState& constraints = contents.streams.at({StreamKind::kConstraints, 1});
  EXPECT_EQ(constraints.records, 3);
  EXPECT_EQ(constraints.duplicates, 1);
  EXPECT_EQ(contents.streams.at({StreamKind::kConstraints, 2}).records, 1);
  // After the restart duplicates are still recognised.
  EXPECT_EQ(AppendOne(store, MakeRecord(5)), AppendStatus::kDuplicate);
}

TEST(GraphStore, BatchWithOneInvalidRecordStoresNothing) {
  TempDir dir;
  const fs::path file = dir / "graph.db";
  GraphStore store(file);
  ASSERT_EQ(AppendOne(store, MakeRecord(0)), AppendStatus::kStored);

  // Invalid values, last in the batch: the records before it were inserted, then rolled back.
  auto bad = std::get<KeyframeRecord>(MakeRecord(4));
  bad.stamp = std::numeric_limits<double>::quiet_NaN();
  try {
    static_cast<void>(store.AppendBatch({MakeRecord(1), MakeRecord(2), MakeRecord(3), bad}));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string()));
    EXPECT_THAT(e.what(), HasSubstr("record 4 of 4"));
    EXPECT_THAT(e.what(), HasSubstr("stamp: not finite"));
    EXPECT_EQ(dynamic_cast<const StoreError*>(&e), nullptr) << "an invalid record is no StoreError";
  }
  // A keyframe stored twice under new sequence numbers: refused by the schema mid-transaction.
  auto twice = std::get<KeyframeRecord>(MakeRecord(0));
  twice.sequence = 100;
  EXPECT_THROW(static_cast<void>(store.AppendBatch({MakeRecord(1), MakeRecord(2), twice})),
               InputError);
  // The bad records on their own.
  auto not_unit = std::get<ConstraintRecord>(MakeRecord(1));
  not_unit.T_from_to.rotation.coeffs() *= 1.01;
  EXPECT_THROW(static_cast<void>(store.AppendConstraint(not_unit)), InputError);
  auto infinite = std::get<ConstraintRecord>(MakeRecord(1));
  infinite.information(2, 4) = std::numeric_limits<double>::infinity();
  try {
    static_cast<void>(store.AppendConstraint(infinite));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("information[16]: not finite"));  // row 2, column 4
  }
  auto unknown_kind = std::get<ConstraintRecord>(MakeRecord(1));
  unknown_kind.kind = static_cast<ConstraintKind>(9);
  EXPECT_THROW(static_cast<void>(store.AppendConstraint(unknown_kind)), InputError);
  auto big = std::get<KeyframeRecord>(MakeRecord(2));
  big.clusters.resize(4097);
  EXPECT_THROW(static_cast<void>(store.AppendKeyframe(big)), InputError);
  auto negative_extent = std::get<KeyframeRecord>(MakeRecord(2));
  negative_extent.clusters.resize(1);
  negative_extent.clusters[0].extent.y() = -1.0;
  EXPECT_THROW(static_cast<void>(store.AppendKeyframe(negative_extent)), InputError);

  auto contents = store.Load();
  ASSERT_EQ(contents.records.size(), 1u);
  EXPECT_EQ(contents.streams.size(), 1u);
  EXPECT_EQ(contents.streams.at({StreamKind::kKeyframes, 1}).records, 1);
  EXPECT_EQ(contents.streams.count({StreamKind::kConstraints, 1}), 0u);

  // The store is usable after the failures, and the rolled-back sequence numbers are free.
  const BatchResult result = store.AppendBatch({MakeRecord(1), MakeRecord(2), MakeRecord(3)});
  EXPECT_EQ(result.stored, 3u);
  contents = store.Load();
  ASSERT_EQ(contents.records.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(Difference(contents.records[i], MakeRecord(i)), "");
}

TEST(GraphStore, OptimizedPosesNeedIncreasingRevisionsAndKeepUnlistedPoses) {
  TempDir dir;
  GraphStore store(dir / "graph.db");
  store.StoreOptimizedPoses(1, {{1, 0, PoseFromIndex(1), 0}, {1, 1, PoseFromIndex(2), 0}});
  store.StoreOptimizedPoses(2, {{1, 1, PoseFromIndex(3), 0}, {2, 0, PoseFromIndex(4), 0}});
  EXPECT_THROW(store.StoreOptimizedPoses(2, {}), InputError);
  OptimizedPose bad{1, 0, PoseFromIndex(5), 0};
  bad.T_world_keyframe.translation.y() = std::nan("");
  EXPECT_THROW(store.StoreOptimizedPoses(3, {bad}), InputError);
  const auto optimized = store.Load().optimized;
  EXPECT_EQ(optimized.revision, 2);
  ASSERT_EQ(optimized.poses.size(), 3u);
  EXPECT_EQ(optimized.poses[0].revision, 1);  // (1, 0) not listed in revision 2
  EXPECT_EQ(PoseDifference(optimized.poses[0].T_world_keyframe, PoseFromIndex(1), "p"), "");
  EXPECT_EQ(optimized.poses[1].revision, 2);
  EXPECT_EQ(PoseDifference(optimized.poses[1].T_world_keyframe, PoseFromIndex(3), "p"), "");
  EXPECT_EQ(optimized.poses[2].robot, 2);
}

// Runs `open` and returns the StoreError's message ("" if none was thrown).
template <class Open>
std::string StoreErrorOf(Open&& open) {
  try {
    open();
  } catch (const StoreError& e) {
    return e.what();
  }
  return {};
}

void ExecSql(const fs::path& file, const char* sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  const int code = sqlite3_exec(db, sql, nullptr, nullptr, &error);
  const std::string message = error != nullptr ? error : "";
  sqlite3_free(error);
  ASSERT_EQ(sqlite3_close(db), SQLITE_OK);
  ASSERT_EQ(code, SQLITE_OK) << message;
}

TEST(GraphStore, BadFilesGiveClearErrorsNamingTheFile) {
  TempDir dir;
  const fs::path garbage = dir / "garbage.db";
  {
    std::ofstream out(garbage, std::ios::binary);
    for (int i = 0; i < 4096; ++i) out.put(static_cast<char>((i * 131 + 7) & 0xff));
  }
  std::string message = StoreErrorOf([&] { GraphStore store(garbage); });
  EXPECT_THAT(message, HasSubstr(garbage.string()));
  EXPECT_THAT(message, HasSubstr("not a Cairn graph store (it is not an SQLite database)"));
  EXPECT_EQ(fs::file_size(garbage), 4096u) << "the garbage file was changed";

  const fs::path foreign = dir / "foreign.db";
  ExecSql(foreign, "CREATE TABLE photos (id INTEGER PRIMARY KEY, name TEXT)");
  message = StoreErrorOf([&] { GraphStore store(foreign); });
  EXPECT_THAT(message, HasSubstr(foreign.string()));
  EXPECT_THAT(message, HasSubstr("not a Cairn graph store"));
  EXPECT_FALSE(fs::exists(foreign.string() + "-wal")) << "the foreign file was put in WAL mode";

  const fs::path newer = dir / "newer.db";
  { GraphStore store(newer); }
  ExecSql(newer, "UPDATE cairn_schema SET version = 2");
  message = StoreErrorOf([&] { GraphStore store(newer); });
  EXPECT_THAT(message, HasSubstr(newer.string()));
  EXPECT_THAT(message, HasSubstr("schema version 2, newer than this build reads (1)"));

  const fs::path no_version = dir / "no_version.db";
  { GraphStore store(no_version); }
  ExecSql(no_version, "DROP TABLE cairn_schema");
  EXPECT_THAT(StoreErrorOf([&] { GraphStore store(no_version); }),
              HasSubstr("no readable schema version"));

  const fs::path missing_dir = dir / "no" / "such" / "dir" / "graph.db";
  message = StoreErrorOf([&] { GraphStore store(missing_dir); });
  EXPECT_THAT(message, HasSubstr(missing_dir.string()));
  EXPECT_THAT(message, HasSubstr("does not exist"));
  EXPECT_FALSE(fs::exists(dir / "no"));

  GraphStoreOptions read_only;
  read_only.read_only = true;
  message = StoreErrorOf([&] { GraphStore store(dir / "absent.db", read_only); });
  EXPECT_THAT(message, HasSubstr("absent.db: open: the file does not exist"));
  GraphStoreOptions no_create;
  no_create.create_if_missing = false;
  EXPECT_THAT(StoreErrorOf([&] { GraphStore store(dir / "absent.db", no_create); }),
              HasSubstr("the file does not exist"));
  EXPECT_FALSE(fs::exists(dir / "absent.db"));
}

TEST(GraphStore, ReadOnlyDirectoryGivesAClearError) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: permissions are not enforced";
  TempDir dir;
  const fs::path locked = dir / "locked";
  fs::create_directories(locked);
  { GraphStore existing(locked / "existing.db"); }
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  const std::string created = StoreErrorOf([&] { GraphStore store(locked / "graph.db"); });
  const std::string opened = StoreErrorOf([&] { GraphStore store(locked / "existing.db"); });
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_THAT(created, HasSubstr((locked / "graph.db").string()));
  EXPECT_THAT(created, HasSubstr("is not writable (the store cannot be created)"));
  EXPECT_THAT(opened, HasSubstr((locked / "existing.db").string()));
  EXPECT_THAT(opened, HasSubstr("is not writable (the store needs its -wal and -shm files"));
}

TEST(GraphStore, ReadOnlyStoreReadsButDoesNotWrite) {
  TempDir dir;
  const fs::path file = dir / "graph.db";
  {
    GraphStore store(file);
    ASSERT_EQ(AppendOne(store, MakeRecord(0)), AppendStatus::kStored);
  }
  GraphStoreOptions options;
  options.read_only = true;
  GraphStore reader(file, options);
  EXPECT_EQ(reader.Load().records.size(), 1u);
  const std::string message = StoreErrorOf(
      [&] { static_cast<void>(reader.AppendKeyframe(std::get<KeyframeRecord>(MakeRecord(2)))); });
  EXPECT_THAT(message, HasSubstr(file.string()));
  EXPECT_THAT(message, HasSubstr("append keyframe (robot 1, id 1, sequence 1)"));
}

// --- SIGKILL mid-run ---------------------------------------------------------------------------

// The child: appends records first, first+1, ... (singles and batches of 3), writing the number
// of committed records to `ack_fd` after each call returns; then waits to be killed.
[[noreturn]] void AppendUntilKilled(const fs::path& file, std::int64_t first, int ack_fd) {
  try {
    GraphStore store(file);
    std::int64_t next = first;
    for (std::int64_t call = 0; next < first + 100000; ++call) {
      if (call % 4 == 3) {
        static_cast<void>(
            store.AppendBatch({MakeRecord(next), MakeRecord(next + 1), MakeRecord(next + 2)}));
        next += 3;
      } else {
        if (AppendOne(store, MakeRecord(next)) != AppendStatus::kStored) _exit(4);
        next += 1;
      }
      const std::int64_t acknowledged = next;
      if (::write(ack_fd, &acknowledged, sizeof(acknowledged)) != sizeof(acknowledged)) _exit(5);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "child: %s\n", e.what());
    _exit(3);
  }
  for (;;) ::pause();
}

// Reads acknowledgements until `until` is reached (or EOF); returns the last one (-1: none).
std::int64_t ReadAcks(int fd, std::int64_t until, int timeout_ms) {
  std::int64_t last = -1;
  while (last < until) {
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready <= 0) break;  // timeout (the caller reports it)
    std::int64_t value = 0;
    const ssize_t n = ::read(fd, &value, sizeof(value));
    if (n == 0) break;  // EOF: the child is gone
    if (n != static_cast<ssize_t>(sizeof(value))) break;
    last = value;
  }
  return last;
}

TEST(GraphStore, SigkillMidRunLosesNothingAcknowledgedAndLeavesNoPartialRecord) {
  TempDir dir;
  const fs::path file = dir / "graph.db";
  std::int64_t stored = 0;
  for (int round = 0; round < 3; ++round) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(fds[0]);
      AppendUntilKilled(file, stored, fds[1]);
    }
    ::close(fds[1]);
    // Let it run a while (generous timeout on a loaded machine), then kill it mid-append.
    const std::int64_t target = stored + 300 + 97 * round;
    std::int64_t acknowledged = ReadAcks(fds[0], target, 120000);
    ::kill(child, SIGKILL);
    // Acknowledgements already in the pipe count too: they were sent after a commit returned.
    const std::int64_t rest = ReadAcks(fds[0], std::numeric_limits<std::int64_t>::max(), 120000);
    acknowledged = std::max(acknowledged, rest);
    ::close(fds[0]);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "the child ended by itself (status " << status << "), see its stderr";
    ASSERT_GE(acknowledged, target) << "round " << round;

    GraphStore store(file);
    const GraphStoreContents contents = store.Load();  // throws on a partial record
    const auto n = static_cast<std::int64_t>(contents.records.size());
    EXPECT_GE(n, acknowledged) << "round " << round << ": acknowledged records lost";
    EXPECT_LE(n, acknowledged + 3) << "round " << round << ": more than one unacknowledged call";
    for (std::int64_t i = 0; i < n; ++i) {
      ASSERT_EQ(Difference(contents.records[static_cast<std::size_t>(i)], MakeRecord(i)), "")
          << "round " << round << ", record " << i;
    }
    std::int64_t in_streams = 0;
    for (const auto& [key, state] : contents.streams) in_streams += state.records;
    EXPECT_EQ(in_streams, n);
    stored = n;
  }
}

// --- a reader beside a writer ------------------------------------------------------------------

TEST(GraphStore, ReaderSeesConsistentSnapshotsWhileAWriterAppends) {
  TempDir dir;
  const fs::path file = dir / "graph.db";
  constexpr std::int64_t kRecords = 1500;
  GraphStore writer(file);
  ASSERT_EQ(AppendOne(writer, MakeRecord(0)), AppendStatus::kStored);

  std::atomic<bool> done{false};
  std::atomic<int> loads{0};
  std::string reader_error;
  std::thread reader([&] {
    try {
      GraphStoreOptions options;
      options.read_only = true;
      GraphStore store(file, options);
      std::size_t previous = 0;
      while (true) {
        const bool last = done.load();
        const GraphStoreContents contents = store.Load();
        ++loads;
        if (contents.records.size() < previous) throw std::runtime_error("records went backwards");
        previous = contents.records.size();
        std::int64_t in_streams = 0;
        for (const auto& [key, state] : contents.streams) in_streams += state.records;
        if (in_streams != static_cast<std::int64_t>(previous)) {
          throw std::runtime_error("streams disagree with the records");
        }
        for (std::size_t i = 0; i < previous; ++i) {
          const std::string d =
              Difference(contents.records[i], MakeRecord(static_cast<std::int64_t>(i)));
          if (!d.empty()) throw std::runtime_error("record " + std::to_string(i) + ": " + d);
        }
        if (last) {
          if (previous != static_cast<std::size_t>(kRecords)) {
            throw std::runtime_error("final load saw " + std::to_string(previous));
          }
          break;
        }
      }
    } catch (const std::exception& e) {
      reader_error = e.what();
    }
  });
  std::string writer_error;
  try {
    for (std::int64_t i = 1; i < kRecords;) {
      if (i % 7 == 0 && i + 3 <= kRecords) {
        if (writer.AppendBatch({MakeRecord(i), MakeRecord(i + 1), MakeRecord(i + 2)}).stored != 3) {
          throw std::runtime_error("batch at " + std::to_string(i) + " not stored");
        }
        i += 3;
      } else {
        if (AppendOne(writer, MakeRecord(i)) != AppendStatus::kStored) {
          throw std::runtime_error("record " + std::to_string(i) + " not stored");
        }
        ++i;
      }
    }
  } catch (const std::exception& e) {
    writer_error = e.what();
  }
  done = true;
  reader.join();
  EXPECT_EQ(writer_error, "");
  EXPECT_EQ(reader_error, "");
  EXPECT_GE(loads.load(), 1);
}

}  // namespace
}  // namespace cairn
