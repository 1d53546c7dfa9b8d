// A store that fails under the backend node: another process holds the database's write lock past
// the busy timeout while samples arrive (SQLITE_BUSY; a full disk or an I/O error takes the same
// path). The node reports health ERROR with the store's message, stops taking samples and
// acknowledges nothing it did not store; once the lock is gone, a node restarted on the same store
// has lost nothing it acknowledged and ends at the poses of an uninterrupted run.

#include <sqlite3.h>

#include <atomic>
#include <set>
#include <thread>
#include <utility>
#include <variant>

#include <gmock/gmock.h>

#include "cairn/nodes/backend_node.h"
#include "cairn/store/graph_store.h"
#include "nodes/backend_process.h"

namespace cairn::nodes {
namespace {

using test::Ack;
using ::testing::HasSubstr;

// Holds the write lock of a SQLite database (BEGIN EXCLUSIVE) while alive.
class WriteLock {
 public:
  explicit WriteLock(const std::filesystem::path& file) {
    if (sqlite3_open(file.c_str(), &db_) != SQLITE_OK) return;
    sqlite3_busy_timeout(db_, 10000);  // waits for a write of the node in progress
    held_ = sqlite3_exec(db_, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr) == SQLITE_OK;
  }
  ~WriteLock() {
    if (held_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    sqlite3_close(db_);
  }
  WriteLock(const WriteLock&) = delete;
  WriteLock& operator=(const WriteLock&) = delete;
  bool held() const { return held_; }

 private:
  sqlite3* db_ = nullptr;
  bool held_ = false;
};

// A BackendNode in this process, run on its own thread until destroyed.
class RunningNode {
 public:
  explicit RunningNode(const BackendNodeOptions& options)
      : node_(options), thread_([this] { node_.Run(stop_); }) {}
  ~RunningNode() {
    stop_ = true;
    node_.Wake();
    thread_.join();
  }
  RunningNode(const RunningNode&) = delete;
  RunningNode& operator=(const RunningNode&) = delete;

 private:
  std::atomic<bool> stop_{false};
  BackendNode node_;
  std::thread thread_;
};

// The integration tests' configuration for node `name` on `store`, with a short busy timeout so
// that a held lock fails the store at once.
BackendNodeOptions NodeOnStore(const std::filesystem::path& dir, const std::string& name,
                               const std::filesystem::path& store) {
  BackendNodeOptions options = ReadBackendNodeOptions(test::WriteBackendConfig(dir, name, store));
  options.service.store.busy_timeout_ms = 200;
  return options;
}

// The (robot, keyframe) and (producer, sequence) keys of what `store` holds.
std::pair<std::set<std::pair<RobotId, SequenceNumber>>,
          std::set<std::pair<RobotId, SequenceNumber>>>
StoredSequences(const std::filesystem::path& store) {
  GraphStoreOptions read_only;
  read_only.read_only = true;
  std::set<std::pair<RobotId, SequenceNumber>> keyframes, constraints;
  for (const GraphRecord& record : GraphStore(store, read_only).Load().records) {
    if (const auto* k = std::get_if<KeyframeRecord>(&record))
      keyframes.insert({k->robot, k->sequence});
    if (const auto* c = std::get_if<ConstraintRecord>(&record))
      constraints.insert({c->producer, c->sequence});
  }
  return {keyframes, constraints};
}

TEST(BackendNodeStore, AFailingStoreStopsTheNodeAndItLosesNothingItAcknowledged) {
  const test::TempDir dir;
  const std::filesystem::path store = dir.path() / "graph.db";
  const int n = 30;
  const test::Script script = test::MakeScript(n);
  const std::size_t total = script.order.size(), half = total / 2;
  GraphService reference(test::ReferenceOptions());  // uninterrupted, in process
  test::TestBus bus;

  std::optional<dds::NodeStatusRecord> failed;
  {
    const RunningNode first(NodeOnStore(dir.path(), "first", store));
    const auto baseline = bus.Handshake("first");
    ASSERT_TRUE(baseline);
    test::TestBus::AddProbes(reference, *baseline);
    test::SubmitScript(reference, script);
    for (std::size_t j = 0; j < half; ++j) test::SendStep(bus, script, j);
    const auto stored = bus.WaitForStatus("first", [&](const dds::NodeStatusRecord& s) {
      return s.accepted == baseline->accepted + half;
    });
    ASSERT_TRUE(stored && stored->accepted == baseline->accepted + half);
    ASSERT_EQ(stored->health, dds::Health::kOk) << stored->last_error;

    {
      const WriteLock lock(store);
      ASSERT_TRUE(lock.held());
      for (std::size_t j = half; j < total; ++j) test::SendStep(bus, script, j);
      failed = bus.WaitForStatus(
          "first", [](const dds::NodeStatusRecord& s) { return s.health == dds::Health::kError; });
      ASSERT_TRUE(failed && failed->health == dds::Health::kError);
    }
    EXPECT_THAT(failed->last_error, HasSubstr("store failed, no longer applying samples"));
    EXPECT_THAT(failed->last_error, HasSubstr(store.string()));
    EXPECT_EQ(failed->accepted, baseline->accepted + half)
        << "no sample is applied past the failure";
    // The lock is gone, but the node stays stopped (it does not half-continue on a store it no
    // longer trusts): a second later nothing more is accepted or acknowledged.
    const auto later = bus.WaitForStatus(
        "first", [](const dds::NodeStatusRecord&) { return false; }, std::chrono::seconds(1));
    ASSERT_TRUE(later);
    EXPECT_EQ(later->accepted, failed->accepted);
    EXPECT_EQ(later->health, dds::Health::kError);
    for (bool keyframes : {true, false})
      for (RobotId robot : {0, 1})
        EXPECT_EQ(Ack(*later, keyframes, robot), Ack(*failed, keyframes, robot));
  }

  // Everything the failed node acknowledged is in the store.
  const auto [keyframes, constraints] = StoredSequences(store);
  for (RobotId robot : {0, 1}) {
    for (SequenceNumber seq = 1; seq <= Ack(*failed, true, robot); ++seq)
      EXPECT_EQ(keyframes.count({robot, seq}), 1u)
          << "acknowledged keyframe " << seq << " of robot " << robot;
    for (SequenceNumber seq = 1; seq <= Ack(*failed, false, robot); ++seq)
      EXPECT_EQ(constraints.count({robot, seq}), 1u)
          << "acknowledged constraint " << seq << " of robot " << robot;
  }

  // A node restarted on the store once the lock is gone continues where the first stopped.
  const RunningNode second(NodeOnStore(dir.path(), "second", store));
  const auto replayed =
      bus.WaitForStatus("second", [](const dds::NodeStatusRecord&) { return true; });
  ASSERT_TRUE(replayed);
  for (bool keyframes_stream : {true, false})
    for (RobotId robot : {0, 1})
      EXPECT_GE(Ack(*replayed, keyframes_stream, robot), Ack(*failed, keyframes_stream, robot));
  const dds::NodeStatusRecord status =
      test::ResendUntilAcknowledged(bus, "second", script, n, *replayed);
  ASSERT_TRUE(test::AllAcknowledged(status, n)) << status.last_error;
  EXPECT_EQ(status.rejected, 0u) << status.last_error;
  EXPECT_EQ(status.health, dds::Health::kOk) << status.last_error;
  const auto poses = bus.LateJoinerPoses();
  ASSERT_EQ(poses.size(), 1u);
  test::ExpectSamePoses(reference.Poses(), poses[0], 1e-6);
}

}  // namespace
}  // namespace cairn::nodes
