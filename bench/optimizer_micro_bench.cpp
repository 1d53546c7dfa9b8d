// Google Benchmark micro-benchmarks of the batch backend: objective evaluation, chordal
// initialisation and the full Optimize, on sphere2500 (shared datasets; skipped with an error when
// absent, CAIRN_SHARED_DATASETS overrides the compiled-in folder) and on synthetic spheres
// (GenerateSyntheticGraph, always available).

#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <variant>

#include <benchmark/benchmark.h>

#include "cairn/backend/initialization.h"
#include "cairn/backend/objective.h"
#include "cairn/backend/optimizer.h"
#include "cairn/datasets/synthetic_graph.h"
#include "cairn/graph/g2o_io.h"

namespace {

std::string SharedDatasetsDir() {
  if (const char* env = std::getenv("CAIRN_SHARED_DATASETS"); env != nullptr && *env != '\0')
    return env;
  return CAIRN_SHARED_DATASETS_DIR;
}

// sphere2500 read once; null when the shared data are absent.
const cairn::PoseGraph3* Sphere2500() {
  static const std::unique_ptr<cairn::PoseGraph3> graph =
      []() -> std::unique_ptr<cairn::PoseGraph3> {
    const std::string path = SharedDatasetsDir() + "/posegraph/3d/sphere2500.g2o";
    if (!std::ifstream(path)) return nullptr;
    cairn::G2oFile file = cairn::ReadG2o(path);
    return std::make_unique<cairn::PoseGraph3>(std::get<cairn::PoseGraph3>(std::move(file.graph)));
  }();
  return graph.get();
}

// Synthetic sphere of `poses` poses, generated once per size.
const cairn::PoseGraph3& SyntheticSphere(std::size_t poses) {
  static std::map<std::size_t, cairn::PoseGraph3> cache;
  auto it = cache.find(poses);
  if (it == cache.end()) {
    cairn::SyntheticGraphOptions options;
    options.kind = cairn::SyntheticKind::kSphere;
    options.poses = poses;
    it = cache
             .emplace(poses,
                      std::get<cairn::PoseGraph3>(cairn::GenerateSyntheticGraph(options).noisy))
             .first;
  }
  return it->second;
}

// Graph selected by the benchmark argument: 0 = sphere2500, otherwise a synthetic sphere of that
// many poses.
const cairn::PoseGraph3* Select(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  if (n != 0) return &SyntheticSphere(n);
  const cairn::PoseGraph3* graph = Sphere2500();
  if (graph == nullptr)
    state.SkipWithError("shared datasets absent: posegraph/3d/sphere2500.g2o not found");
  return graph;
}

void Label(benchmark::State& state, const cairn::PoseGraph3& graph) {
  state.SetLabel((state.range(0) == 0 ? std::string("sphere2500") : "synthetic sphere") + ", " +
                 std::to_string(graph.NumVertices()) + " poses, " +
                 std::to_string(graph.NumConstraints()) + " edges");
}

template <cairn::ObjectiveKind kKind>
void BM_EvaluateObjective(benchmark::State& state) {
  const cairn::PoseGraph3* graph = Select(state);
  if (graph == nullptr) return;
  for (auto _ : state) benchmark::DoNotOptimize(cairn::EvaluateObjective(*graph, kKind));
  Label(state, *graph);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(graph->NumConstraints()));
}
BENCHMARK_TEMPLATE(BM_EvaluateObjective, cairn::ObjectiveKind::kDefault)
    ->Arg(0)
    ->Arg(10000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_EvaluateObjective, cairn::ObjectiveKind::kG2o)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_EvaluateObjective, cairn::ObjectiveKind::kSeSync)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond);

void BM_InitializeChordal(benchmark::State& state) {
  const cairn::PoseGraph3* graph = Select(state);
  if (graph == nullptr) return;
  const std::set<cairn::VertexId> anchors = cairn::GaugeVertices(*graph);
  for (auto _ : state) {
    state.PauseTiming();
    cairn::PoseGraph3 copy = *graph;
    state.ResumeTiming();
    cairn::InitializeChordal(copy, anchors);
    benchmark::DoNotOptimize(copy.vertices.begin()->second.translation.data());
    benchmark::ClobberMemory();
  }
  Label(state, *graph);
}
BENCHMARK(BM_InitializeChordal)->Arg(0)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_Optimize(benchmark::State& state) {
  const cairn::PoseGraph3* graph = Select(state);
  if (graph == nullptr) return;
  double objective = 0.0;
  int iterations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    cairn::PoseGraph3 copy = *graph;
    state.ResumeTiming();
    const cairn::OptimizationSummary summary = cairn::Optimize(copy, cairn::OptimizerOptions{});
    objective = summary.final_objective;
    iterations = summary.iterations;
    if (!summary.usable) state.SkipWithError(("solve not usable: " + summary.message).c_str());
  }
  Label(state, *graph);
  state.counters["objective"] = objective;
  state.counters["lm_iterations"] = iterations;
}
BENCHMARK(BM_Optimize)->Arg(0)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
