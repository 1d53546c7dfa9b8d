// Append rate of the durable graph store (store/graph_store.h): one record per transaction vs
// batches of 3 (a keyframe, its odometry constraint and a loop constraint), with WAL +
// synchronous=NORMAL (survives a process crash) vs FULL (survives a power loss). The store lives
// in $CAIRN_BENCH_DIR, else the system temporary directory: the rates depend on its file system.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cairn/store/graph_store.h"

namespace {

using namespace cairn;
namespace fs = std::filesystem;

fs::path BenchDirectory() {
  const char* env = std::getenv("CAIRN_BENCH_DIR");
  return fs::path(env != nullptr ? env : fs::temp_directory_path().string()) /
         ("cairn_graph_store_bench_" + std::to_string(::getpid()));
}

KeyframeRecord Keyframe(std::int64_t id) {
  KeyframeRecord k;
  k.robot = 1;
  k.keyframe = id;
  k.sequence = id;
  k.stamp = 1.7e9 + 0.033 * static_cast<double>(id);
  k.T_world_keyframe = Pose3::FromRotationVector(Eigen::Vector3d(0.01 * id, 0.2, -0.1),
                                                 Eigen::Vector3d(0.1 * id, 1.0, 2.0));
  k.clusters.resize(5);  // a few cluster summaries
  for (std::size_t i = 0; i < k.clusters.size(); ++i)
    k.clusters[i].id = static_cast<std::uint32_t>(i);
  return k;
}

ConstraintRecord Constraint(std::int64_t sequence, std::int64_t from, std::int64_t to,
                            ConstraintKind kind) {
  ConstraintRecord c;
  c.from = {1, from};
  c.to = {1, to};
  c.producer = 1;
  c.kind = kind;
  c.T_from_to =
      Pose3::FromRotationVector(Eigen::Vector3d(0.01, 0.02, 0.03), Eigen::Vector3d(0.1, 0.0, 0.01));
  c.information = Eigen::Matrix<double, 6, 6>::Identity() * 400.0;
  c.sequence = sequence;
  return c;
}

GraphStoreOptions Options(benchmark::State& state) {
  GraphStoreOptions options;
  options.synchronous = state.range(0) == 0 ? GraphStoreOptions::Synchronous::kNormal
                                            : GraphStoreOptions::Synchronous::kFull;
  state.SetLabel(state.range(0) == 0 ? "synchronous=NORMAL" : "synchronous=FULL");
  return options;
}

// Keyframe and constraint records alternately, one transaction each.
void BM_AppendSingle(benchmark::State& state) {
  const fs::path dir = BenchDirectory();
  fs::create_directories(dir);
  {
    GraphStore store(dir / "single.db", Options(state));
    std::int64_t i = 0;
    for (auto _ : state) {
      const AppendStatus status = i % 2 == 0
                                      ? store.AppendKeyframe(Keyframe(i / 2))
                                      : store.AppendConstraint(Constraint(
                                            i / 2, i / 2 - 1, i / 2, ConstraintKind::kOdometry));
      benchmark::DoNotOptimize(status);
      ++i;
    }
    state.counters["records/s"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  }
  fs::remove_all(dir);
}

// A keyframe, its odometry constraint and a loop constraint in one transaction.
void BM_AppendBatch3(benchmark::State& state) {
  const fs::path dir = BenchDirectory();
  fs::create_directories(dir);
  {
    GraphStore store(dir / "batch.db", Options(state));
    std::int64_t i = 0;
    std::vector<GraphRecord> batch(3);
    for (auto _ : state) {
      batch[0] = Keyframe(i);
      batch[1] = Constraint(2 * i, i - 1, i, ConstraintKind::kOdometry);
      batch[2] = Constraint(2 * i + 1, i / 2, i, ConstraintKind::kLoop);
      benchmark::DoNotOptimize(store.AppendBatch(batch));
      ++i;
    }
    state.counters["records/s"] = benchmark::Counter(3.0 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  }
  fs::remove_all(dir);
}

BENCHMARK(BM_AppendSingle)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("full")
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_AppendBatch3)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("full")
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
