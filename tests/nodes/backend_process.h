#pragma once
// The integration tests' view of a backend: a `cairn node backend` process (BackendProcess), the
// test's own participant publishing samples and reading status and poses (TestBus), and the
// sample graphs (truth on a circle, slightly noisy measurements).

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cairn/dds/config.h"
#include "cairn/dds/conversions.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/reader.h"
#include "cairn/dds/topic.h"
#include "cairn/dds/waitset.h"
#include "cairn/dds/writer.h"
#include "cairn/store/graph_service.h"

extern char** environ;

namespace cairn::nodes::test {

// Generous: the machine has 2 cores shared by several people. Passing tests return early.
inline constexpr std::chrono::seconds kTimeout(90);

// A domain of this test process (1..200 from the pid, never ROS 2's 0) and a topic suffix of this
// test, so that concurrent tests never see each other's samples.
inline std::uint32_t TestDomain() { return 1 + static_cast<std::uint32_t>(getpid()) % 200; }
inline std::string TopicSuffix() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return "_" + std::to_string(getpid()) + "_" + (info != nullptr ? info->name() : "x");
}

// A fresh folder for one test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("cairn_nodes_" + std::to_string(getpid()) + "_" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Converged solves, so that runs that took different paths to the optimum agree to well below
// 1e-6 (the default tolerance, 1e-6 relative cost decrease, stops a few 1e-6 m short).
inline constexpr double kFunctionTolerance = 1e-12;

inline GraphServiceOptions ReferenceOptions() {
  GraphServiceOptions options;
  options.incremental.solver.function_tolerance = kFunctionTolerance;
  return options;
}

// Writes a node configuration for a backend named `name` (store "" = in memory).
inline std::filesystem::path WriteBackendConfig(const std::filesystem::path& dir,
                                                const std::string& name,
                                                const std::filesystem::path& store = {}) {
  nlohmann::json backend = {
      {"name", name}, {"status_period_ms", 100}, {"function_tolerance", kFunctionTolerance}};
  if (!store.empty()) backend["store"] = store.string();
  const nlohmann::json config = {
      {"domain", TestDomain()}, {"topic_suffix", TopicSuffix()}, {"backend", backend}};
  const std::filesystem::path file = dir / (name + ".json");
  std::ofstream(file) << config.dump(2);
  return file;
}

// `cairn node backend --config FILE`, output into LOG; SIGKILLed if still running at the end.
class BackendProcess {
 public:
  BackendProcess(const std::filesystem::path& config, const std::filesystem::path& log)
      : log_(log) {
    std::vector<std::string> args = {CAIRN_BINARY, "node", "backend", "--config", config.string()};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(&a[0]);
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~BackendProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  BackendProcess(const BackendProcess&) = delete;
  BackendProcess& operator=(const BackendProcess&) = delete;

  bool started() const { return pid_ > 0; }
  void Signal(int signal_number) const {
    if (pid_ > 0) kill(pid_, signal_number);
  }
  // The exit code; -1 - signal for a process killed by a signal; -1000 on timeout.
  int Wait(std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (pid_ > 0) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1 - WTERMSIG(status);
      }
      if (std::chrono::steady_clock::now() >= deadline) return -1000;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1000;
  }
  std::string Log() const {
    std::ifstream in(log_);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
};

// The test's side of the bus: writers of keyframes and constraints, a reader of the status.
class TestBus {
 public:
  TestBus()
      : participant_(TestDomain(), dds::LoopbackConfig()),
        keyframe_topic_(participant_, dds::topics::kKeyframes + TopicSuffix()),
        constraint_topic_(participant_, dds::topics::kConstraints + TopicSuffix()),
        poses_topic_(participant_, dds::topics::kOptimizedPoses + TopicSuffix()),
        status_topic_(participant_, dds::topics::kStatus + TopicSuffix()),
        keyframes_(participant_, keyframe_topic_),
        constraints_(participant_, constraint_topic_),
        status_(participant_, status_topic_) {}

  // Until the backend's readers are matched (their samples would be lost before: volatile).
  bool WaitForBackend() const {
    return keyframes_.WaitForReaders(1, kTimeout) && constraints_.WaitForReaders(1, kTimeout);
  }
  void Send(const KeyframeRecord& r) const { keyframes_.Write(dds::ToIdl(r).msg); }
  void Send(const ConstraintRecord& r) const { constraints_.Write(dds::ToIdl(r).msg); }
  void SendRaw(const dds::msg::Keyframe& m) const { keyframes_.Write(m); }
  void SendRaw(const dds::msg::Constraint& m) const { constraints_.Write(m); }

  // The handshake makes sure both sides matched before the test's samples go out (keyframes are
  // transient-local now, so none would be lost, but the baseline status must be the backend's):
  // a probe keyframe of robot kProbeRobot - 1 (which may be lost), an acknowledgement round trip
  // (which completes only once the reader knows the writer), a probe of kProbeRobot (which cannot
  // be lost), then the status of node `name` that acknowledges the second probe (the first one,
  // sent before it, has been handled or dropped by then). Returns that status: the baseline of
  // the counters. The probes are keyframes of their own robots; AddProbes adds them to a
  // reference service.
  static constexpr RobotId kProbeRobot = 99;
  static KeyframeRecord Probe(RobotId robot) {
    KeyframeRecord r;
    r.robot = robot;
    r.keyframe = 0;
    r.sequence = 1;
    r.T_world_keyframe.translation = Eigen::Vector3d(1000.0 + robot, 0.0, 0.0);
    return r;
  }
  std::optional<dds::NodeStatusRecord> Handshake(const std::string& name) const {
    if (!WaitForBackend()) return std::nullopt;
    Send(Probe(kProbeRobot - 1));
    if (!keyframes_.WaitForAcks(kTimeout)) return std::nullopt;
    Send(Probe(kProbeRobot));
    return WaitForStatus(name, [](const dds::NodeStatusRecord& s) {
      for (const dds::StreamSequence& a : s.acknowledged)
        if (a.stream.kind == StreamKind::kKeyframes && a.stream.producer == kProbeRobot)
          return a.sequence == 1;
      return false;
    });
  }
  static void AddProbes(GraphService& reference, const dds::NodeStatusRecord& baseline) {
    for (const dds::StreamSequence& a : baseline.acknowledged)
      if (a.stream.kind == StreamKind::kKeyframes && a.stream.producer >= kProbeRobot - 1)
        reference.Submit(Probe(a.stream.producer));
  }

  // Takes status samples until one of node `name` satisfies `done` (-> it) or `timeout` passes
  // (-> the last one of that node seen, if any).
  std::optional<dds::NodeStatusRecord> WaitForStatus(
      const std::string& name, const std::function<bool(const dds::NodeStatusRecord&)>& done,
      std::chrono::milliseconds timeout = kTimeout) const {
    std::optional<dds::NodeStatusRecord> last;
    dds::WaitSet waitset(participant_);
    waitset.Attach(status_, 1);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      waitset.Wait(std::chrono::milliseconds(100));
      const auto loan = status_.Take();
      bool satisfied = false;
      loan.ForEachValid([&](const dds::msg::NodeStatus& m) {
        dds::NodeStatusRecord r = dds::FromIdl(m);
        if (r.node_name != name) return;
        satisfied = done(r);
        last = std::move(r);
      });
      if (satisfied) return last;
    }
    return last;
  }

  // The poses a subscriber joining now receives (transient-local history): every sample that
  // arrives in the first batch, waiting up to `timeout` for one.
  std::vector<dds::OptimizedPosesRecord> LateJoinerPoses() const {
    const dds::Participant late(TestDomain(), dds::LoopbackConfig());
    const dds::Topic<dds::msg::OptimizedPoses> topic(late, poses_topic_.name());
    dds::Qos qos = dds::OptimizedPosesQos();
    qos.KeepAll();  // the reader keeps whatever history the writer offers
    const dds::Reader<dds::msg::OptimizedPoses> reader(late, topic, qos);
    dds::WaitSet waitset(late);
    waitset.Attach(reader, 1);
    std::vector<dds::OptimizedPosesRecord> got;
    const auto deadline = std::chrono::steady_clock::now() + kTimeout;
    while (got.empty() && std::chrono::steady_clock::now() < deadline) {
      waitset.Wait(std::chrono::milliseconds(200));
      reader.Take().ForEachValid(
          [&](const dds::msg::OptimizedPoses& m) { got.push_back(dds::FromIdl(m)); });
    }
    return got;
  }

 private:
  dds::Participant participant_;
  dds::Topic<dds::msg::Keyframe> keyframe_topic_;
  dds::Topic<dds::msg::Constraint> constraint_topic_;
  dds::Topic<dds::msg::OptimizedPoses> poses_topic_;
  dds::Topic<dds::msg::NodeStatus> status_topic_;
  dds::Writer<dds::msg::Keyframe> keyframes_;
  dds::Writer<dds::msg::Constraint> constraints_;
  dds::Reader<dds::msg::NodeStatus> status_;
};

// ---- sample graphs ---------------------------------------------------------------------------

// Keyframe k of robot r on a circle of radius 3 m (n keyframes per turn), robots 20 m apart.
inline Pose3 Truth(RobotId robot, VertexId k, int n) {
  const double a = 2.0 * M_PI * static_cast<double>(k) / n;
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())),
               Eigen::Vector3d(20.0 * robot + 3.0 * std::cos(a), 3.0 * std::sin(a), 0.05 * k));
}

inline KeyframeRecord Keyframe(RobotId robot, VertexId k, SequenceNumber seq, int n) {
  KeyframeRecord r;
  r.robot = robot;
  r.keyframe = k;
  r.sequence = seq;
  r.stamp = 100.0 + 0.1 * k;
  Pose3 drifted = Truth(robot, k, n);  // the frontend's drifting estimate
  drifted.translation += Eigen::Vector3d(0.01 * k, -0.015 * k, 0.004 * k);
  r.T_world_keyframe = drifted;
  return r;
}

// The measured pose of b in a: the truth with a small deterministic error (so that loops are
// inconsistent and the optimum is not the truth).
inline ConstraintRecord Between(RobotId robot, VertexId a, VertexId b, SequenceNumber seq, int n,
                                ConstraintKind kind = ConstraintKind::kOdometry) {
  ConstraintRecord c;
  c.from = {robot, a};
  c.to = {robot, b};
  c.producer = robot;
  c.kind = kind;
  Pose3 measured = Truth(robot, a, n).inverse() * Truth(robot, b, n);
  const double e = std::sin(1.7 * a + 0.3 * b + robot);
  measured.translation += 0.02 * Eigen::Vector3d(e, -0.5 * e, 0.25 * e);
  measured.rotation =
      (measured.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(
                               0.01 * e, Eigen::Vector3d(0.3, 0.4, 0.866).normalized())))
          .normalized();
  c.T_from_to = measured;
  c.information = ConstraintRecord::Information::Identity() * 100.0;
  c.information.bottomRightCorner<3, 3>() *= 10.0;
  c.sequence = seq;
  c.stamp = 100.0 + 0.1 * b;
  return c;
}

// Every pose of `actual` equals the one of `expected` with the same key within `tolerance` (metres
// and radians), and both name the same keyframes.
inline void ExpectSamePoses(const OptimizedPoses& expected, const dds::OptimizedPosesRecord& actual,
                            double tolerance) {
  ASSERT_EQ(expected.poses.size(), actual.poses.size());
  for (std::size_t i = 0; i < expected.poses.size(); ++i) {
    const OptimizedPose& e = expected.poses[i];
    const dds::KeyframePose& a = actual.poses[i];
    EXPECT_EQ(e.robot, a.key.robot);
    EXPECT_EQ(e.keyframe, a.key.keyframe);
    EXPECT_LT((e.T_world_keyframe.translation - a.T_world_keyframe.translation).norm(), tolerance)
        << "robot " << e.robot << " keyframe " << e.keyframe;
    EXPECT_LT(e.T_world_keyframe.rotation.angularDistance(a.T_world_keyframe.rotation), tolerance)
        << "robot " << e.robot << " keyframe " << e.keyframe;
  }
}

inline SequenceNumber Acknowledged(const dds::NodeStatusRecord& s, StreamKind kind, RobotId id) {
  for (const dds::StreamSequence& a : s.acknowledged)
    if (a.stream.kind == kind && a.stream.producer == id) return a.sequence;
  return 0;
}

// ---- a two-robot script ------------------------------------------------------------------------

// Two robots' samples in publication order (each robot: keyframe k, then odometry k-1 -> k; a
// loop back to keyframe 0 at the end); every stream's sequence numbers run 1..n.
struct Script {
  std::vector<KeyframeRecord> keyframes;
  std::vector<ConstraintRecord> constraints;
  std::vector<std::pair<bool, std::size_t>> order;  // (is keyframe, index)
};

inline Script MakeScript(int n) {
  Script s;
  for (int k = 0; k < n; ++k) {
    for (RobotId robot : {0, 1}) {
      s.order.push_back({true, s.keyframes.size()});
      s.keyframes.push_back(Keyframe(robot, k, k + 1, n));
      if (k == 0) continue;
      s.order.push_back({false, s.constraints.size()});
      s.constraints.push_back(Between(robot, k - 1, k, k, n));
    }
  }
  for (RobotId robot : {0, 1}) {
    s.order.push_back({false, s.constraints.size()});
    s.constraints.push_back(Between(robot, n - 1, 0, n, n, ConstraintKind::kLoop));
  }
  return s;
}

inline SequenceNumber Ack(const dds::NodeStatusRecord& s, bool keyframes, RobotId robot) {
  return Acknowledged(s, keyframes ? StreamKind::kKeyframes : StreamKind::kConstraints, robot);
}

// Sample j of the script (its publication order) onto the bus.
inline void SendStep(const TestBus& bus, const Script& script, std::size_t j) {
  const auto& [is_keyframe, i] = script.order[j];
  if (is_keyframe) {
    bus.Send(script.keyframes[i]);
  } else {
    bus.Send(script.constraints[i]);
  }
}

// The whole script submitted to `reference` in publication order, then a full update.
inline void SubmitScript(GraphService& reference, const Script& script) {
  for (const auto& [is_keyframe, i] : script.order) {
    if (is_keyframe) {
      reference.Submit(script.keyframes[i]);
    } else {
      reference.Submit(script.constraints[i]);
    }
  }
  reference.Update(UpdateMode::kFull);
}

// Every stream of both robots acknowledged up to n (MakeScript(n)).
inline bool AllAcknowledged(const dds::NodeStatusRecord& s, int n) {
  for (bool keyframes : {true, false})
    for (RobotId robot : {0, 1})
      if (Ack(s, keyframes, robot) != static_cast<SequenceNumber>(n)) return false;
  return true;
}

// What a producer does for a node (re)started on a store: resends every sample above the
// acknowledged point of its stream until node `name` acknowledges all (keyframes are volatile:
// those sent while no backend ran are gone; a resend may also reach the new reader before
// discovery completes, hence the repetition). Returns the last status of `name` seen (starting
// from `status`).
inline dds::NodeStatusRecord ResendUntilAcknowledged(const TestBus& bus, const std::string& name,
                                                     const Script& script, int n,
                                                     dds::NodeStatusRecord status) {
  const auto done = [n](const dds::NodeStatusRecord& s) { return AllAcknowledged(s, n); };
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  while (!done(status) && std::chrono::steady_clock::now() < deadline) {
    for (std::size_t j = 0; j < script.order.size(); ++j) {
      const auto& [is_keyframe, i] = script.order[j];
      const SequenceNumber seq =
          is_keyframe ? script.keyframes[i].sequence : script.constraints[i].sequence;
      const RobotId robot =
          is_keyframe ? script.keyframes[i].robot : script.constraints[i].producer;
      if (seq > Ack(status, is_keyframe, robot)) SendStep(bus, script, j);
    }
    if (auto s = bus.WaitForStatus(name, done, std::chrono::seconds(2))) status = *s;
  }
  return status;
}

}  // namespace cairn::nodes::test
