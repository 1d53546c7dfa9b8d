// Load on one backend node (nodes/backend_node.h) over loopback DDS: R robots (default 3), each a
// publisher with its own participant and thread, send a keyframe and its odometry constraint at
// RATE per second (default 30) for SECONDS (default 60) into one in-process BackendNode with a
// durable store. Repeated with 0, 1,000 and 5,000 keyframes already in the graph (preloaded into
// the store, replayed and fully solved before the clock starts).
//
// Reported per case: samples lost (sent but not acknowledged, or rejected; must be 0), and the
// latency from a constraint's publication to the arrival, at a separate subscriber, of the first
// OptimizedPoses that include it (the node's on_spin hook records which constraint sequence
// numbers each published revision contains; the subscriber records when each revision arrives),
// as p50/p99/max; also the node's update times. Target: p99 < 33 ms (one sensor frame).
//
//   cairn_backend_load_bench [--seconds S] [--rate HZ] [--robots R] [--preload N,N,...]
//                            [--json FILE]

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cairn/dds/config.h"
#include "cairn/dds/conversions.h"
#include "cairn/dds/participant.h"
#include "cairn/dds/reader.h"
#include "cairn/dds/topic.h"
#include "cairn/dds/waitset.h"
#include "cairn/dds/writer.h"
#include "cairn/nodes/backend_node.h"
#include "cairn/store/graph_service.h"

namespace {

using namespace cairn;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

struct Args {
  double seconds = 60.0;
  double rate = 30.0;
  int robots = 3;
  std::vector<int> preloads = {0, 1000, 5000};
  std::string json;
};

Args ParseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) throw std::runtime_error("missing value after " + flag);
    const std::string value = argv[++i];
    if (flag == "--seconds") {
      a.seconds = std::stod(value);
    } else if (flag == "--rate") {
      a.rate = std::stod(value);
    } else if (flag == "--robots") {
      a.robots = std::stoi(value);
    } else if (flag == "--json") {
      a.json = value;
    } else if (flag == "--preload") {
      a.preloads.clear();
      std::stringstream list(value);
      for (std::string item; std::getline(list, item, ',');) a.preloads.push_back(std::stoi(item));
    } else {
      throw std::runtime_error("unknown option " + flag);
    }
  }
  if (a.seconds <= 0 || a.rate <= 0 || a.robots < 1) throw std::runtime_error("bad arguments");
  return a;
}

// Robot r's keyframe k: a slow helix, robots 50 m apart.
Pose3 Truth(RobotId robot, VertexId k) {
  const double a = 0.02 * static_cast<double>(k);
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())),
               Eigen::Vector3d(50.0 * robot + 10.0 * std::cos(a), 10.0 * std::sin(a), 0.01 * k));
}

KeyframeRecord Keyframe(RobotId robot, VertexId k) {
  KeyframeRecord r;
  r.robot = robot;
  r.keyframe = k;
  r.sequence = k + 1;
  r.stamp = 1000.0 + k / 30.0;
  r.T_world_keyframe = Truth(robot, k);
  r.T_world_keyframe.translation += Eigen::Vector3d(0.001 * k, 0.0, 0.0);  // drift
  return r;
}

ConstraintRecord Odometry(RobotId robot, VertexId k) {  // k-1 -> k, sequence k
  ConstraintRecord c;
  c.from = {robot, k - 1};
  c.to = {robot, k};
  c.producer = robot;
  c.kind = ConstraintKind::kOdometry;
  c.T_from_to = Truth(robot, k - 1).inverse() * Truth(robot, k);
  c.T_from_to.translation += Eigen::Vector3d(0.002 * std::sin(0.7 * k), 0.0, 0.0);
  c.information = 100.0 * ConstraintRecord::Information::Identity();
  c.sequence = k;
  c.stamp = 1000.0 + k / 30.0;
  return c;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());  // nearest rank
  const double rank = std::ceil(p * static_cast<double>(v.size()));
  return v[static_cast<std::size_t>(
      std::clamp(rank - 1.0, 0.0, static_cast<double>(v.size() - 1)))];
}

struct CaseResult {
  int preload = 0;
  std::size_t keyframes_sent = 0, constraints_sent = 0, lost = 0, rejected = 0, gaps = 0;
  std::vector<double> latency_ms;
  std::vector<double> update_ms;
  double replay_seconds = 0;
  std::size_t graph_keyframes_at_start = 0;
};

CaseResult RunCase(const Args& args, int preload, std::uint32_t domain) {
  CaseResult result;
  result.preload = preload;
  const fs::path dir = fs::temp_directory_path() / ("cairn_load_bench_" + std::to_string(getpid()) +
                                                    "_" + std::to_string(preload));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const VertexId first = (preload + args.robots - 1) / args.robots;  // per robot, in the graph
  result.graph_keyframes_at_start = static_cast<std::size_t>(first * args.robots);

  nodes::BackendNodeOptions options;
  options.node.domain = domain;
  options.node.cyclone_config = dds::LoopbackConfig();
  options.node.topic_suffix = "_load_" + std::to_string(getpid()) + "_" + std::to_string(preload);
  options.service.store_file = dir / "graph.db";
  if (first > 0) {  // preload the store as an earlier run of the node would have left it
    GraphService service(options.service);
    for (RobotId r = 0; r < args.robots; ++r)
      for (VertexId k = 0; k < first; ++k) {
        service.Submit(Keyframe(r, k));
        if (k > 0) service.Submit(Odometry(r, k));
      }
    service.Update(UpdateMode::kFull);
    service.Checkpoint();
  }

  const auto replay_start = Clock::now();
  nodes::BackendNode node(options);
  while (node.service().HasPendingChanges()) node.SpinOnce(std::chrono::milliseconds(0));
  result.replay_seconds = std::chrono::duration<double>(Clock::now() - replay_start).count();

  // Which constraint sequence numbers (per robot) each published revision includes.
  std::map<std::int64_t, std::vector<SequenceNumber>> included;
  std::mutex included_mutex;
  std::atomic<bool> stop_node{false};
  std::thread node_thread([&] {
    node.Run(stop_node, [&](const nodes::SpinReport& report) {
      if (report.updated) result.update_ms.push_back(1000.0 * report.update.seconds);
      if (report.published_revision <= 0) return;
      const GraphServiceStatus status = node.Status();
      std::vector<SequenceNumber> acks(static_cast<std::size_t>(args.robots), 0);
      for (RobotId r = 0; r < args.robots; ++r) {
        const auto it = status.acknowledged.find({StreamKind::kConstraints, r});
        if (it != status.acknowledged.end()) acks[static_cast<std::size_t>(r)] = it->second;
      }
      const std::lock_guard<std::mutex> lock(included_mutex);
      included[report.published_revision] = std::move(acks);
    });
  });

  // The subscriber: when each revision arrives.
  std::map<std::int64_t, Clock::time_point> arrival;
  std::mutex arrival_mutex;
  std::atomic<bool> stop_subscriber{false};
  const dds::Participant sub_participant(domain, options.node.cyclone_config);
  const dds::Topic<dds::msg::OptimizedPoses> poses_topic(
      sub_participant, options.node.Topic(dds::topics::kOptimizedPoses));
  dds::Qos sub_qos = dds::OptimizedPosesQos();
  sub_qos.KeepAll();
  const dds::Reader<dds::msg::OptimizedPoses> poses_reader(sub_participant, poses_topic, sub_qos);
  std::thread subscriber([&] {
    dds::WaitSet waitset(sub_participant);
    waitset.Attach(poses_reader, 1);
    while (!stop_subscriber) {
      waitset.Wait(std::chrono::milliseconds(50));
      const auto loan = poses_reader.Take(256);
      const auto now = Clock::now();
      const std::lock_guard<std::mutex> lock(arrival_mutex);
      loan.ForEachValid([&](const dds::msg::OptimizedPoses& m) {
        arrival.emplace(static_cast<std::int64_t>(m.graph_revision), now);
      });
    }
  });

  // The publishers: one participant and thread per robot.
  const int per_robot = static_cast<int>(std::lround(args.seconds * args.rate));
  std::vector<std::vector<Clock::time_point>> sent_at(
      static_cast<std::size_t>(args.robots),
      std::vector<Clock::time_point>(static_cast<std::size_t>(first + per_robot + 1)));
  std::vector<std::thread> publishers;
  std::atomic<int> ready{0};
  std::atomic<bool> go{false};
  std::atomic<std::size_t> keyframes_sent{0}, constraints_sent{0};
  for (RobotId r = 0; r < args.robots; ++r) {
    publishers.emplace_back([&, r] {
      const dds::Participant participant(domain, options.node.cyclone_config);
      const dds::Topic<dds::msg::Keyframe> kt(participant,
                                              options.node.Topic(dds::topics::kKeyframes));
      const dds::Topic<dds::msg::Constraint> ct(participant,
                                                options.node.Topic(dds::topics::kConstraints));
      const dds::Writer<dds::msg::Keyframe> kw(participant, kt);
      const dds::Writer<dds::msg::Constraint> cw(participant, ct);
      kw.WaitForReaders(1, std::chrono::seconds(30));
      cw.WaitForReaders(1, std::chrono::seconds(30));
      ++ready;
      while (!go) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const auto period = std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(1.0 / args.rate));
      auto next = Clock::now() + period * r / args.robots;  // robots out of phase
      for (VertexId k = first; k < first + per_robot; ++k) {
        std::this_thread::sleep_until(next);
        next += period;
        kw.Write(dds::ToIdl(Keyframe(r, k)).msg);
        ++keyframes_sent;
        if (k == 0) continue;
        const auto out = dds::ToIdl(Odometry(r, k));
        sent_at[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)] = Clock::now();
        cw.Write(out.msg);
        ++constraints_sent;
      }
      kw.WaitForAcks(std::chrono::seconds(30));
      cw.WaitForAcks(std::chrono::seconds(30));
    });
  }
  while (ready < args.robots) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  go = true;
  for (std::thread& t : publishers) t.join();
  result.keyframes_sent = keyframes_sent;
  result.constraints_sent = constraints_sent;

  // Everything acknowledged (or the node is stuck: then the difference is what was lost).
  auto all_acknowledged = [&] {
    const dds::NodeStatusRecord s = node.LastStatus();
    std::size_t acked = 0;
    for (const dds::StreamSequence& a : s.acknowledged) {
      const SequenceNumber base = a.stream.kind == StreamKind::kKeyframes ? first : first - 1;
      acked += static_cast<std::size_t>(
          std::max<SequenceNumber>(0, a.sequence - std::max<SequenceNumber>(0, base)));
    }
    return acked;
  };
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (all_acknowledged() < result.keyframes_sent + result.constraints_sent &&
         Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  auto last_arrived = [&] {  // the newest published revision has reached the subscriber
    std::int64_t published = 0;
    {
      const std::lock_guard<std::mutex> lock(included_mutex);
      if (!included.empty()) published = included.rbegin()->first;
    }
    const std::lock_guard<std::mutex> lock(arrival_mutex);
    return !arrival.empty() && arrival.rbegin()->first >= published;
  };
  while (!last_arrived() && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  stop_node = true;
  node_thread.join();
  stop_subscriber = true;
  subscriber.join();

  const dds::NodeStatusRecord status = node.LastStatus();
  result.rejected = status.rejected;
  result.gaps = status.gaps;
  const std::size_t acked = all_acknowledged();
  const std::size_t total = result.keyframes_sent + result.constraints_sent;
  result.lost = (total > acked ? total - acked : 0) + result.rejected + result.gaps;

  for (RobotId r = 0; r < args.robots; ++r) {
    for (VertexId k = std::max<VertexId>(first, 1); k < first + per_robot; ++k) {
      // The first revision including constraint k of robot r, then the first arrival at or after
      // it.
      auto rev = std::find_if(included.begin(), included.end(), [&](const auto& entry) {
        return entry.second[static_cast<std::size_t>(r)] >= k;
      });
      if (rev == included.end()) continue;
      const auto arrived = arrival.lower_bound(rev->first);
      if (arrived == arrival.end()) continue;
      const auto sent = sent_at[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)];
      result.latency_ms.push_back(
          std::chrono::duration<double, std::milli>(arrived->second - sent).count());
    }
  }
  fs::remove_all(dir);
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args args = ParseArgs(argc, argv);
    const std::uint32_t domain = 1 + static_cast<std::uint32_t>(getpid()) % 200;
    nlohmann::json cases = nlohmann::json::array();
    std::printf("%d robots x %.0f keyframes/s for %.0f s into one backend node (store on %s)\n",
                args.robots, args.rate, args.seconds, fs::temp_directory_path().c_str());
    std::printf("%8s %10s %10s %6s %9s %9s %9s %9s %11s %11s\n", "preload", "keyframes", "constr.",
                "lost", "measured", "p50 ms", "p99 ms", "max ms", "upd p50 ms", "upd p99 ms");
    bool ok = true;
    for (int preload : args.preloads) {
      const CaseResult r = RunCase(args, preload, domain);
      const double p50 = Percentile(r.latency_ms, 0.5), p99 = Percentile(r.latency_ms, 0.99);
      const double max = r.latency_ms.empty()
                             ? std::nan("")
                             : *std::max_element(r.latency_ms.begin(), r.latency_ms.end());
      const double u50 = Percentile(r.update_ms, 0.5), u99 = Percentile(r.update_ms, 0.99);
      std::printf("%8zu %10zu %10zu %6zu %9zu %9.2f %9.2f %9.2f %11.2f %11.2f\n",
                  r.graph_keyframes_at_start, r.keyframes_sent, r.constraints_sent, r.lost,
                  r.latency_ms.size(), p50, p99, max, u50, u99);
      std::fflush(stdout);
      ok = ok && r.lost == 0 && r.latency_ms.size() == r.constraints_sent;
      cases.push_back({{"preload_keyframes", r.graph_keyframes_at_start},
                       {"keyframes_sent", r.keyframes_sent},
                       {"constraints_sent", r.constraints_sent},
                       {"lost", r.lost},
                       {"rejected", r.rejected},
                       {"gaps", r.gaps},
                       {"latency_measured", r.latency_ms.size()},
                       {"latency_p50_ms", p50},
                       {"latency_p99_ms", p99},
                       {"latency_max_ms", max},
                       {"updates", r.update_ms.size()},
                       {"update_p50_ms", u50},
                       {"update_p99_ms", u99},
                       {"replay_and_first_solve_s", r.replay_seconds},
                       {"p99_below_33ms", p99 < 33.0}});
    }
    if (!args.json.empty()) {
      const nlohmann::json out = {{"robots", args.robots},
                                  {"rate_hz", args.rate},
                                  {"seconds", args.seconds},
                                  {"cores", std::thread::hardware_concurrency()},
                                  {"cases", cases}};
      std::ofstream(args.json) << out.dump(2) << "\n";
    }
    return ok ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "cairn_backend_load_bench: " << e.what() << "\n";
    return 1;
  }
}
