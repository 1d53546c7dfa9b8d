// Candidate retrieval over a growing place database (Google Benchmark): 1,000 and 10,000 places
// of 15 faces each, one query of 15 faces whose colours, sizes and shapes are spread as on the
// synthetic room's keyframes (random colours, 0.1-1 m rectangles and triangles, any in-plane
// rotation). Target (issue 17): <= 5 ms with 1,000 places, <= 20 ms with 10,000. Results go to
// docs/benchmarks.md.
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "cairn/loop_closure/place_database.h"

namespace {

using namespace cairn;

constexpr double kPi = 3.14159265358979323846;

LandmarkFace RandomFace(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  LandmarkFace f;
  f.mean_rgb = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  f.mean_lab = Eigen::Vector3d(100 * unit(rng), 160 * unit(rng) - 80, 160 * unit(rng) - 80);
  const double a = 0.1 + 0.9 * unit(rng), b = 0.1 + (a - 0.1) * unit(rng);
  f.extent_m = Eigen::Vector2d(a, b);
  const double turn = kPi * unit(rng);
  std::vector<Eigen::Vector2d> polygon;
  const int corners = unit(rng) < 0.7 ? 4 : 3;
  for (int k = 0; k < corners; ++k) {
    const double t = turn + 2 * kPi * k / corners;
    polygon.emplace_back((k % 2 ? a : b) * std::cos(t), (k % 2 ? a : b) * std::sin(t));
  }
  f.shape = EdgeOrientationHistogram(polygon, 36);
  f.centroid_camera = Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, 1.0 + 2.0 * unit(rng));
  return f;
}

Place RandomPlace(std::mt19937& rng, int keyframe_id) {
  Place p;
  p.keyframe_id = keyframe_id;
  p.path_length_m = 0.5 * keyframe_id;
  for (int k = 0; k < 15; ++k) p.faces.push_back(RandomFace(rng));
  return p;
}

void BM_Candidates(benchmark::State& state) {
  const int places = static_cast<int>(state.range(0));
  std::mt19937 rng(17);
  PlaceDatabase database;
  for (int i = 0; i < places; ++i) database.Add(RandomPlace(rng, i));
  const Place query = RandomPlace(rng, places + 100);
  std::size_t found = 0;
  for (auto _ : state) {
    const auto candidates = database.Candidates(query);
    found = candidates.size();
    benchmark::DoNotOptimize(candidates);
  }
  state.counters["faces"] = static_cast<double>(database.FaceCount());
  state.counters["candidates"] = static_cast<double>(found);
  state.SetLabel(std::to_string(places) + " places of 15 faces, a query of 15 faces");
}

}  // namespace

BENCHMARK(BM_Candidates)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
