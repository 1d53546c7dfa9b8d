// Incremental replay benchmark: feeds a pose graph, constraint by constraint, into
// cairn::IncrementalOptimizer3 (or ...2 for 2D files) as a running SLAM front end would, and times
// every update.
//
//   cairn_incremental_replay_bench [FILE.g2o | --synthetic N [--kind sphere|grid|manhattan]]
//                                  [--full-every K | --full-on-loop] [--local-hops H]
//                                  [--local-max-vertices M] [--csv FILE] [--label TEXT]
//
// Replay order: constraints sorted (stably) by max(from, to), so a vertex appears with the first
// constraint that reaches it. That constraint's other end is already in the optimiser; the new
// vertex is added with the prediction T_world_other * T_other_new, then the constraint. After every
// constraint an Update(kLocal) runs (the "odometry" update when it brought a new vertex, the
// "loop" update otherwise). A kFull update runs every K vertices (--full-every, default 100), or,
// with --full-on-loop, once after each vertex whose constraints included a loop (the constraints
// that reach an existing vertex). At the end one more kFull update runs, and the objective is
// compared with a batch Optimize (chordal initialisation, default settings) of the same graph.
//
// Default input: <shared datasets>/posegraph/3d/sphere2500.g2o (CAIRN_SHARED_DATASETS overrides
// the compiled-in folder). Output: a Markdown report on stdout, progress on stderr.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "cairn/backend/incremental_optimizer.h"
#include "cairn/backend/optimizer.h"
#include "cairn/datasets/synthetic_graph.h"
#include "cairn/graph/g2o_io.h"

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct Args {
  std::string input;
  std::size_t synthetic_poses = 0;
  std::string synthetic_kind = "sphere";
  std::size_t full_every = 100;
  bool full_on_loop = false;
  int local_hops = -1;
  long local_max_vertices = -1;
  std::string csv;
  std::string label;
};

std::string SharedDatasetsDir() {
  if (const char* env = std::getenv("CAIRN_SHARED_DATASETS"); env != nullptr && *env != '\0')
    return env;
  return CAIRN_SHARED_DATASETS_DIR;
}

[[noreturn]] void Usage(const std::string& error) {
  std::cerr
      << "cairn_incremental_replay_bench: " << error << "\n"
      << "usage: cairn_incremental_replay_bench [FILE.g2o | --synthetic N [--kind KIND]]\n"
      << "       [--full-every K | --full-on-loop] [--local-hops H] [--local-max-vertices M]\n"
      << "       [--csv FILE] [--label TEXT]\n";
  std::exit(2);
}

Args ParseArgs(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--synthetic") {
      args.synthetic_poses = std::stoul(value());
    } else if (a == "--kind") {
      args.synthetic_kind = value();
    } else if (a == "--full-every") {
      args.full_every = std::stoul(value());
    } else if (a == "--full-on-loop") {
      args.full_on_loop = true;
    } else if (a == "--local-hops") {
      args.local_hops = std::stoi(value());
    } else if (a == "--local-max-vertices") {
      args.local_max_vertices = std::stol(value());
    } else if (a == "--csv") {
      args.csv = value();
    } else if (a == "--label") {
      args.label = value();
    } else if (a == "-h" || a == "--help") {
      Usage("help");
    } else if (!a.empty() && a[0] == '-') {
      Usage("unknown option " + a);
    } else {
      args.input = a;
    }
  }
  if (args.input.empty() && args.synthetic_poses == 0)
    args.input = SharedDatasetsDir() + "/posegraph/3d/sphere2500.g2o";
  return args;
}

// One timed update.
struct Sample {
  std::size_t vertices = 0;  // in the optimiser after this update
  bool full = false;
  bool new_vertex = false;  // local update after a constraint that brought a new vertex
  double seconds = 0.0;     // wall time of Add* + Update
  int iterations = 0;
  std::size_t free_poses = 0;
};

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double rank = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const auto hi = std::min(lo + 1, v.size() - 1);
  const double f = rank - static_cast<double>(lo);
  return v[lo] * (1.0 - f) + v[hi] * f;
}

std::string Ms(double seconds) {
  char buf[32];
  if (std::isnan(seconds)) return "-";
  std::snprintf(buf, sizeof(buf), seconds < 0.01 ? "%.2f" : "%.1f", seconds * 1e3);
  return buf;
}

struct Result {
  std::vector<Sample> samples;
  std::size_t vertices = 0;
  std::size_t constraints = 0;
  double replay_seconds = 0.0;
  double objective_before_final_full = 0.0;
  double objective_incremental = 0.0;  // after the final full update
  double final_full_seconds = 0.0;
  double objective_batch = 0.0;
  double batch_seconds = 0.0;
  int batch_iterations = 0;
  std::size_t unusable_updates = 0;
};

template <class PoseT>
Result Replay(const cairn::BasicPoseGraph<PoseT>& graph, const Args& args) {
  using Constraint = cairn::BasicConstraint<PoseT>;
  Result result;

  std::vector<Constraint> order = graph.constraints;
  std::stable_sort(order.begin(), order.end(), [](const Constraint& a, const Constraint& b) {
    return std::max(a.from, a.to) < std::max(b.from, b.to);
  });

  cairn::IncrementalOptions options;
  if (args.local_hops >= 0) options.local_hops = args.local_hops;
  if (args.local_max_vertices >= 0)
    options.local_max_vertices = static_cast<std::size_t>(args.local_max_vertices);
  cairn::BasicIncrementalOptimizer<PoseT> optimizer(options);

  auto pose_of = [&](cairn::VertexId id) {
    const auto it = graph.vertices.find(id);
    return it != graph.vertices.end() ? it->second : PoseT::Identity();
  };

  const auto replay_start = Clock::now();
  auto last_progress = Clock::now();
  bool vertex_had_loop = false;
  std::size_t vertices_at_last_full = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Constraint& c = order[k];
    const auto start = Clock::now();
    bool new_vertex = false;
    if (!optimizer.HasVertex(c.from) && !optimizer.HasVertex(c.to)) {
      // First constraint of a (new) connected component: its older end keeps its file value.
      optimizer.AddVertex(std::min(c.from, c.to), pose_of(std::min(c.from, c.to)));
    }
    if (!optimizer.HasVertex(c.to)) {
      optimizer.AddVertex(c.to, optimizer.Pose(c.from) * c.T_from_to);
      new_vertex = true;
    } else if (!optimizer.HasVertex(c.from)) {
      optimizer.AddVertex(c.from, optimizer.Pose(c.to) * c.T_from_to.inverse());
      new_vertex = true;
    }
    optimizer.AddConstraint(c);
    const cairn::UpdateSummary local = optimizer.Update(cairn::UpdateMode::kLocal);
    Sample s;
    s.seconds = SecondsSince(start);
    s.vertices = optimizer.NumVertices();
    s.new_vertex = new_vertex;
    s.iterations = local.iterations;
    s.free_poses = local.free_poses;
    if (!local.usable) ++result.unusable_updates;
    result.samples.push_back(s);
    if (!new_vertex) vertex_had_loop = true;

    // End of this vertex's batch of constraints?
    const bool batch_end = k + 1 == order.size() ||
                           std::max(order[k + 1].from, order[k + 1].to) != std::max(c.from, c.to);
    bool run_full = false;
    if (args.full_on_loop) {
      run_full = batch_end && vertex_had_loop;
    } else if (args.full_every > 0) {
      run_full = batch_end && optimizer.NumVertices() >= vertices_at_last_full + args.full_every;
    }
    if (batch_end) vertex_had_loop = false;
    if (run_full) {
      vertices_at_last_full = optimizer.NumVertices();
      const auto full_start = Clock::now();
      const cairn::UpdateSummary full = optimizer.Update(cairn::UpdateMode::kFull);
      Sample f;
      f.seconds = SecondsSince(full_start);
      f.vertices = optimizer.NumVertices();
      f.full = true;
      f.iterations = full.iterations;
      f.free_poses = full.free_poses;
      if (!full.usable) ++result.unusable_updates;
      result.samples.push_back(f);
    }
    if (SecondsSince(last_progress) > 5.0) {
      last_progress = Clock::now();
      std::fprintf(stderr, "  replay: %zu/%zu constraints, %zu vertices, %.1f s\n", k + 1,
                   order.size(), optimizer.NumVertices(), SecondsSince(replay_start));
    }
  }
  result.replay_seconds = SecondsSince(replay_start);
  result.vertices = optimizer.NumVertices();
  result.constraints = optimizer.NumConstraints();
  result.objective_before_final_full = optimizer.Objective();

  const auto final_start = Clock::now();
  const cairn::UpdateSummary final_full = optimizer.Update(cairn::UpdateMode::kFull);
  result.final_full_seconds = SecondsSince(final_start);
  if (!final_full.usable) ++result.unusable_updates;
  result.objective_incremental = optimizer.Objective();

  cairn::BasicPoseGraph<PoseT> batch = optimizer.Graph();
  const auto batch_start = Clock::now();
  const cairn::OptimizationSummary summary = cairn::Optimize(batch, cairn::OptimizerOptions{});
  result.batch_seconds = SecondsSince(batch_start);
  result.objective_batch = summary.final_objective;
  result.batch_iterations = summary.iterations;
  return result;
}

void Report(const Result& r, const Args& args, const std::string& name, int dimension) {
  std::vector<const Sample*> local;
  std::vector<const Sample*> full;
  for (const Sample& s : r.samples) (s.full ? full : local).push_back(&s);

  const std::string cadence = args.full_on_loop ? std::string("full after every loop batch")
                              : args.full_every > 0
                                  ? "full every " + std::to_string(args.full_every) + " vertices"
                                  : std::string("no full updates during the replay");
  std::printf("### Incremental replay: %s (%dD, %zu vertices, %zu constraints; %s)\n\n",
              name.c_str(), dimension, r.vertices, r.constraints, cadence.c_str());
  std::printf(
      "Replay wall time %.2f s: %zu local updates, %zu full updates%s.\n\n", r.replay_seconds,
      local.size(), full.size(),
      r.unusable_updates
          ? (", " + std::to_string(r.unusable_updates) + " updates reported not usable").c_str()
          : "");

  // Local-update latency binned by graph size.
  const std::size_t n = std::max<std::size_t>(r.vertices, 1);
  std::size_t width = n <= 1500 ? 250 : n <= 3000 ? 500 : 1000;
  std::printf(
      "Local updates (ms; \"odometry\" = the constraint brought a new vertex, \"loop\" = it "
      "joined two existing ones):\n\n");
  std::printf("| vertices | updates | odometry p50 | p90 | p99 | max | loop p50 | p99 | max |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t lo = 0; lo < n; lo += width) {
    const std::size_t hi = std::min(lo + width, n);
    std::vector<double> odo;
    std::vector<double> loop;
    for (const Sample* s : local) {
      if (s->vertices > lo && s->vertices <= hi) (s->new_vertex ? odo : loop).push_back(s->seconds);
    }
    if (odo.empty() && loop.empty()) continue;
    std::printf("| %zu-%zu | %zu | %s | %s | %s | %s | %s | %s | %s |\n", lo + 1, hi,
                odo.size() + loop.size(), Ms(Percentile(odo, 50)).c_str(),
                Ms(Percentile(odo, 90)).c_str(), Ms(Percentile(odo, 99)).c_str(),
                Ms(Percentile(odo, 100)).c_str(), Ms(Percentile(loop, 50)).c_str(),
                Ms(Percentile(loop, 99)).c_str(), Ms(Percentile(loop, 100)).c_str());
  }
  {
    std::vector<double> odo;
    std::vector<double> all;
    for (const Sample* s : local) {
      all.push_back(s->seconds);
      if (s->new_vertex) odo.push_back(s->seconds);
    }
    std::printf("| all | %zu | %s | %s | %s | %s | (all local) p50 %s | p99 %s | max %s |\n\n",
                all.size(), Ms(Percentile(odo, 50)).c_str(), Ms(Percentile(odo, 90)).c_str(),
                Ms(Percentile(odo, 99)).c_str(), Ms(Percentile(odo, 100)).c_str(),
                Ms(Percentile(all, 50)).c_str(), Ms(Percentile(all, 99)).c_str(),
                Ms(Percentile(all, 100)).c_str());
  }

  if (!full.empty()) {
    std::printf("Full updates (warm-started), time against graph size:\n\n");
    std::printf("| vertices | full updates | median ms | max ms | median iterations |\n");
    std::printf("|---|---|---|---|---|\n");
    for (std::size_t lo = 0; lo < n; lo += width) {
      const std::size_t hi = std::min(lo + width, n);
      std::vector<double> t;
      std::vector<double> it;
      for (const Sample* s : full) {
        if (s->vertices > lo && s->vertices <= hi) {
          t.push_back(s->seconds);
          it.push_back(s->iterations);
        }
      }
      if (t.empty()) continue;
      std::printf("| %zu-%zu | %zu | %s | %s | %.0f |\n", lo + 1, hi, t.size(),
                  Ms(Percentile(t, 50)).c_str(), Ms(Percentile(t, 100)).c_str(),
                  Percentile(it, 50));
    }
    std::printf("\n");
  }

  const double rel =
      (r.objective_incremental - r.objective_batch) / std::max(std::abs(r.objective_batch), 1e-300);
  std::printf("| objective (default) | value |\n|---|---|\n");
  std::printf("| incremental, at the end of the replay | %.10g |\n", r.objective_before_final_full);
  std::printf("| incremental, after one final full update (%.1f ms) | %.10g |\n",
              r.final_full_seconds * 1e3, r.objective_incremental);
  std::printf("| batch Optimize, chordal start (%.1f ms, %d iterations) | %.10g |\n",
              r.batch_seconds * 1e3, r.batch_iterations, r.objective_batch);
  std::printf("| relative difference incremental - batch | %.3g |\n\n", rel);
}

void WriteCsv(const Result& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "index,mode,new_vertex,vertices,seconds,iterations,free_poses\n";
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const Sample& s = r.samples[i];
    out << i << ',' << (s.full ? "full" : "local") << ',' << (s.new_vertex ? 1 : 0) << ','
        << s.vertices << ',' << s.seconds << ',' << s.iterations << ',' << s.free_poses << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args args = ParseArgs(argc, argv);
    cairn::AnyPoseGraph graph;
    std::string name;
    if (args.synthetic_poses > 0) {
      cairn::SyntheticGraphOptions options;
      options.poses = args.synthetic_poses;
      options.kind = args.synthetic_kind == "grid"        ? cairn::SyntheticKind::kGrid
                     : args.synthetic_kind == "manhattan" ? cairn::SyntheticKind::kManhattan
                                                          : cairn::SyntheticKind::kSphere;
      graph = cairn::GenerateSyntheticGraph(options).noisy;
      name = "synthetic " + std::string(cairn::ToString(options.kind)) + " " +
             std::to_string(args.synthetic_poses);
    } else {
      std::ifstream probe(args.input);
      if (!probe) {
        std::printf("_skipped: %s not found (shared datasets absent; use --synthetic N)_\n\n",
                    args.input.c_str());
        std::cerr << "cairn_incremental_replay_bench: " << args.input << " not found, skipped\n";
        return 0;
      }
      graph = cairn::ReadG2o(args.input).graph;
      const auto slash = args.input.find_last_of('/');
      const auto dir =
          slash == std::string::npos ? std::string::npos : args.input.find_last_of('/', slash - 1);
      name = dir == std::string::npos ? args.input : args.input.substr(dir + 1);
    }
    if (!args.label.empty()) name = args.label;
    std::cerr << "incremental replay: " << name << "\n";
    const int dimension = cairn::Dimension(graph);
    const Result result = std::visit([&](const auto& g) { return Replay(g, args); }, graph);
    Report(result, args, name, dimension);
    if (!args.csv.empty()) WriteCsv(result, args.csv);
  } catch (const std::exception& e) {
    std::cerr << "cairn_incremental_replay_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
