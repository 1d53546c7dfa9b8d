// Over 400 lines: the three graph skeletons share one noise and information assembly.
#include "cairn/datasets/synthetic_graph.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Information used for a block whose noise is 0 (exact measurements).
constexpr double kNoiseFreeInformation = 1e6;
// Manhattan: probability of a +-90 degree turn before each step.
constexpr double kManhattanTurnProbability = 0.3;

// SplitMix64 finaliser: decorrelates the per-purpose seeds derived from the user's seed.
std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// A random stream with portable uniform and normal sampling on top of std::mt19937_64 (whose
// output sequence the standard specifies exactly, unlike the std distributions).
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream) : engine_(SplitMix64(seed ^ SplitMix64(stream))) {}

  // Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  // Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform();  // (0, 1]: log(u1) is finite
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * kPi * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

  // True with probability p (always draws, so the stream does not depend on p).
  bool Bernoulli(double p) { return Uniform() < p; }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Stream ids: independent streams for the path, the loop selection and the measurement noise.
constexpr std::uint64_t kWalkStream = 1;
constexpr std::uint64_t kLoopStream = 2;
constexpr std::uint64_t kNoiseStream = 3;

struct Edge {
  VertexId from;
  VertexId to;
  ConstraintKind kind;
};

// The true poses and the edge list of a generated graph, before measurements are sampled.
template <class PoseT>
struct Skeleton {
  std::vector<PoseT> poses;  // T_world_vertex, indexed by vertex id
  std::vector<Edge> edges;   // ordered by `to`, the odometry edge (to-1, to) first
};

double InformationFor(double sigma) {
  return sigma > 0.0 ? 1.0 / (sigma * sigma) : kNoiseFreeInformation;
}

template <class PoseT>
typename BasicConstraint<PoseT>::Information MakeInformation(double sigma_t, double sigma_r) {
  using Information = typename BasicConstraint<PoseT>::Information;
  constexpr int kTranslationDim = PoseT::kDimension;
  Information information = Information::Zero();
  for (int k = 0; k < PoseT::kTangentDim; ++k) {
    information(k, k) = InformationFor(k < kTranslationDim ? sigma_t : sigma_r);
  }
  return information;
}

// T * perturbation: translation + sigma_t * n, rotation * Exp(sigma_r * n). Always draws six
// normals; a zero sigma leaves that part bitwise unchanged.
Pose3 Perturb(const Pose3& T, double sigma_t, double sigma_r, Rng& rng) {
  Eigen::Vector3d dt, dr;
  for (int k = 0; k < 3; ++k) dt[k] = rng.Normal();
  for (int k = 0; k < 3; ++k) dr[k] = rng.Normal();
  Pose3 result = T;
  if (sigma_t > 0.0) result.translation += sigma_t * dt;
  if (sigma_r > 0.0) {
    result.rotation =
        T.rotation * Pose3::FromRotationVector(sigma_r * dr, Eigen::Vector3d::Zero()).rotation;
    result.rotation.normalize();
  }
  return result;
}

Pose2 Perturb(const Pose2& T, double sigma_t, double sigma_r, Rng& rng) {
  Eigen::Vector2d dt;
  for (int k = 0; k < 2; ++k) dt[k] = rng.Normal();
  const double dtheta = rng.Normal();
  Pose2 result = T;
  if (sigma_t > 0.0) result.translation += sigma_t * dt;
  if (sigma_r > 0.0) result.theta = WrapAngle(T.theta + sigma_r * dtheta);
  return result;
}

// Samples the measurements of `skeleton` and assembles the noisy and the true graph.
template <class PoseT>
SyntheticGraph Assemble(const Skeleton<PoseT>& skeleton, const SyntheticGraphOptions& options) {
  using Graph = BasicPoseGraph<PoseT>;
  using Constraint = BasicConstraint<PoseT>;
  const std::size_t n = skeleton.poses.size();
  const auto information =
      MakeInformation<PoseT>(options.noise_translation, options.noise_rotation);
  Rng noise(options.seed, kNoiseStream);

  Graph truth, noisy;
  truth.constraints.reserve(skeleton.edges.size());
  noisy.constraints.reserve(skeleton.edges.size());
  std::vector<PoseT> dead_reckoning(n);
  dead_reckoning[0] = skeleton.poses[0];
  for (const Edge& edge : skeleton.edges) {
    Constraint c;
    c.from = edge.from;
    c.to = edge.to;
    c.kind = edge.kind;
    c.information = information;
    c.T_from_to = skeleton.poses[static_cast<std::size_t>(edge.from)].inverse() *
                  skeleton.poses[static_cast<std::size_t>(edge.to)];
    truth.constraints.push_back(c);
    c.T_from_to = Perturb(c.T_from_to, options.noise_translation, options.noise_rotation, noise);
    if (edge.kind == ConstraintKind::kOdometry) {
      dead_reckoning[static_cast<std::size_t>(edge.to)] =
          dead_reckoning[static_cast<std::size_t>(edge.from)] * c.T_from_to;
    }
    noisy.constraints.push_back(c);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<VertexId>(i);
    truth.vertices.emplace_hint(truth.vertices.end(), id, skeleton.poses[i]);
    noisy.vertices.emplace_hint(noisy.vertices.end(), id, dead_reckoning[i]);
  }
  SyntheticGraph result;
  result.noisy = std::move(noisy);
  result.truth = std::move(truth);
  return result;
}

// A rotation with columns (x, y = z cross x, z); x and z unit and orthogonal.
Eigen::Quaterniond FromAxes(const Eigen::Vector3d& x, const Eigen::Vector3d& z) {
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = z.cross(x);
  m.col(2) = z;
  Eigen::Quaterniond q(m);
  q.normalize();
  return q;
}

void AddOdometry(std::size_t i, std::vector<Edge>& edges) {
  edges.push_back(
      {static_cast<VertexId>(i - 1), static_cast<VertexId>(i), ConstraintKind::kOdometry});
}

void AddLoop(std::size_t from, std::size_t to, std::vector<Edge>& edges) {
  edges.push_back({static_cast<VertexId>(from), static_cast<VertexId>(to), ConstraintKind::kLoop});
}

// ---- sphere -----------------------------------------------------------------------------------

Skeleton<Pose3> SphereSkeleton(const SyntheticGraphOptions& options) {
  const std::size_t n = options.poses;
  const std::size_t ring = std::max<std::size_t>(
      3, static_cast<std::size_t>(std::llround(std::sqrt(static_cast<double>(n)))));
  const double radius = static_cast<double>(ring) / (2.0 * kPi);
  const double dphi = 2.0 * kPi / static_cast<double>(ring);  // per pose
  const double dtheta = kPi / static_cast<double>(n + ring);  // per pose
  Skeleton<Pose3> skeleton;
  skeleton.poses.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double phi = dphi * static_cast<double>(i % ring);
    const double theta = dtheta * (static_cast<double>(i) + 0.5 * static_cast<double>(ring));
    const double cp = std::cos(phi), sp = std::sin(phi), ct = std::cos(theta), st = std::sin(theta);
    const Eigen::Vector3d normal(st * cp, st * sp, ct);
    // d(position)/di / radius: tangent to the sphere, never zero (st > 0).
    Eigen::Vector3d forward(ct * cp * dtheta - st * sp * dphi, ct * sp * dtheta + st * cp * dphi,
                            -st * dtheta);
    forward -= normal * normal.dot(forward);
    forward.normalize();
    skeleton.poses[i] = Pose3(FromAxes(forward, normal), radius * normal);
  }
  Rng loops(options.seed, kLoopStream);
  skeleton.edges.reserve(2 * n);
  for (std::size_t i = 1; i < n; ++i) {
    AddOdometry(i, skeleton.edges);
    if (i < ring) continue;
    // Nearest of the three poses of the previous turn around the same azimuth (i-R preferred on
    // ties). i-R+1 <= i-2 since R >= 3, so no candidate duplicates the odometry edge.
    const Eigen::Vector3d& p = skeleton.poses[i].translation;
    std::size_t best = i - ring;
    double best_d2 = (skeleton.poses[best].translation - p).squaredNorm();
    for (std::size_t j : {i - ring - 1, i - ring + 1}) {
      if (i == ring && j != i - ring + 1) continue;  // i-R-1 does not exist for i == R
      const double d2 = (skeleton.poses[j].translation - p).squaredNorm();
      if (d2 < best_d2) {
        best = j;
        best_d2 = d2;
      }
    }
    if (loops.Bernoulli(options.loop_probability)) AddLoop(best, i, skeleton.edges);
  }
  return skeleton;
}

// ---- grid -------------------------------------------------------------------------------------

class Lattice {
 public:
  explicit Lattice(std::size_t n) {
    side_ = static_cast<std::size_t>(std::llround(std::cbrt(static_cast<double>(n))));
    while (side_ * side_ * side_ < n) ++side_;
    while (side_ > 1 && (side_ - 1) * (side_ - 1) * (side_ - 1) >= n) --side_;
  }
  std::size_t side() const { return side_; }

  // Lattice coordinates of the i-th pose of the boustrophedon walk.
  std::array<std::size_t, 3> Coordinates(std::size_t i) const {
    const std::size_t s = side_;
    const std::size_t z = i / (s * s);
    const std::size_t row = (i % (s * s)) / s;
    const std::size_t col = i % s;
    const std::size_t global_row = z * s + row;
    const std::size_t x = global_row % 2 == 0 ? col : s - 1 - col;
    const std::size_t y = z % 2 == 0 ? row : s - 1 - row;
    return {x, y, z};
  }

  // Inverse of Coordinates (may be >= N for cells of the unfinished last layer).
  std::size_t Index(std::size_t x, std::size_t y, std::size_t z) const {
    const std::size_t s = side_;
    const std::size_t row = z % 2 == 0 ? y : s - 1 - y;
    const std::size_t global_row = z * s + row;
    const std::size_t col = global_row % 2 == 0 ? x : s - 1 - x;
    return z * s * s + row * s + col;
  }

 private:
  std::size_t side_ = 1;
};

Eigen::Vector3d ToVector(const std::array<std::size_t, 3>& c) {
  return Eigen::Vector3d(static_cast<double>(c[0]), static_cast<double>(c[1]),
                         static_cast<double>(c[2]));
}

Skeleton<Pose3> GridSkeleton(const SyntheticGraphOptions& options) {
  const std::size_t n = options.poses;
  const Lattice lattice(n);
  const std::size_t s = lattice.side();
  Skeleton<Pose3> skeleton;
  skeleton.poses.resize(n);
  std::vector<Eigen::Vector3d> positions(n);
  for (std::size_t i = 0; i < n; ++i) positions[i] = ToVector(lattice.Coordinates(i));
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d forward =
        i + 1 < n ? positions[i + 1] - positions[i] : positions[i] - positions[i - 1];
    const Eigen::Vector3d up =
        forward.z() != 0.0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    skeleton.poses[i] = Pose3(FromAxes(forward, up), positions[i]);
  }
  Rng loops(options.seed, kLoopStream);
  skeleton.edges.reserve(3 * n);
  std::vector<std::size_t> candidates;
  for (std::size_t i = 1; i < n; ++i) {
    AddOdometry(i, skeleton.edges);
    const auto c = lattice.Coordinates(i);
    candidates.clear();
    for (int axis = 0; axis < 3; ++axis) {
      for (int step : {-1, 1}) {
        if (step < 0 && c[axis] == 0) continue;
        if (step > 0 && c[axis] + 1 >= s) continue;
        auto neighbour = c;
        neighbour[axis] = step < 0 ? c[axis] - 1 : c[axis] + 1;
        const std::size_t j = lattice.Index(neighbour[0], neighbour[1], neighbour[2]);
        if (j + 1 < i) candidates.push_back(j);  // visited before, and not the odometry edge
      }
    }
    std::sort(candidates.begin(), candidates.end());
    for (std::size_t j : candidates) {
      if (loops.Bernoulli(options.loop_probability)) AddLoop(j, i, skeleton.edges);
    }
  }
  return skeleton;
}

// ---- manhattan --------------------------------------------------------------------------------

Skeleton<Pose2> ManhattanSkeleton(const SyntheticGraphOptions& options) {
  const std::size_t n = options.poses;
  const auto width =
      std::max<long long>(2, static_cast<long long>(std::ceil(std::sqrt(static_cast<double>(n)))));
  const long long lo = -(width / 2), hi = lo + width - 1;  // cell coordinates in [lo, hi]
  constexpr std::array<int, 4> kDx = {1, 0, -1, 0};
  constexpr std::array<int, 4> kDy = {0, 1, 0, -1};
  constexpr std::array<double, 4> kTheta = {0.0, kPi / 2.0, kPi, -kPi / 2.0};

  // Per cell: the earliest and the two latest visits (-1: none).
  struct Visits {
    long long first = -1, second_last = -1, last = -1;
  };
  std::vector<Visits> cells(static_cast<std::size_t>(width * width));
  const auto cell_of = [&](long long x, long long y) -> Visits& {
    return cells[static_cast<std::size_t>((x - lo) * width + (y - lo))];
  };

  Rng walk(options.seed, kWalkStream);
  Rng loops(options.seed, kLoopStream);
  Skeleton<Pose2> skeleton;
  skeleton.poses.resize(n);
  skeleton.edges.reserve(2 * n);
  long long x = 0, y = 0;
  int heading = 0;
  skeleton.poses[0] = Pose2(0.0, 0.0, kTheta[0]);
  cell_of(0, 0).first = cell_of(0, 0).last = 0;
  std::vector<long long> targets;
  for (std::size_t i = 1; i < n; ++i) {
    const bool turn = walk.Uniform() < kManhattanTurnProbability;
    const int side = walk.Uniform() < 0.5 ? 1 : -1;
    // Preferred turn first, then the alternatives; with width >= 2 one of them stays in the box.
    const std::array<int, 3> options_in_order =
        turn ? std::array<int, 3>{side, -side, 0} : std::array<int, 3>{0, side, -side};
    for (int t : options_in_order) {
      const int h = (heading + t + 4) % 4;
      const long long nx = x + kDx[static_cast<std::size_t>(h)];
      const long long ny = y + kDy[static_cast<std::size_t>(h)];
      if (nx < lo || nx > hi || ny < lo || ny > hi) continue;
      heading = h;
      x = nx;
      y = ny;
      break;
    }
    skeleton.poses[i] = Pose2(static_cast<double>(x), static_cast<double>(y),
                              kTheta[static_cast<std::size_t>(heading)]);
    AddOdometry(i, skeleton.edges);
    Visits& visits = cell_of(x, y);
    targets.clear();
    for (long long j : {visits.first, visits.second_last, visits.last}) {
      if (j >= 0 && std::find(targets.begin(), targets.end(), j) == targets.end()) {
        targets.push_back(j);
      }
    }
    std::sort(targets.begin(), targets.end());
    for (long long j : targets) {
      // A cell is never revisited one step later (no U-turns), so j < i-1.
      if (loops.Bernoulli(options.loop_probability)) {
        AddLoop(static_cast<std::size_t>(j), i, skeleton.edges);
      }
    }
    const auto id = static_cast<long long>(i);
    if (visits.first < 0) visits.first = id;
    visits.second_last = visits.last;
    visits.last = id;
  }
  return skeleton;
}

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

std::string Str(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

const char* ToString(SyntheticKind kind) {
  switch (kind) {
    case SyntheticKind::kSphere:
      return "sphere";
    case SyntheticKind::kGrid:
      return "grid";
    case SyntheticKind::kManhattan:
      return "manhattan";
  }
  return "unknown";
}

std::optional<SyntheticKind> SyntheticKindFromString(const std::string& text) {
  for (SyntheticKind kind :
       {SyntheticKind::kSphere, SyntheticKind::kGrid, SyntheticKind::kManhattan})
    if (text == ToString(kind)) return kind;
  return std::nullopt;
}

bool SyntheticGraphOptions::IsValid(std::string* error) const {
  if (kind != SyntheticKind::kSphere && kind != SyntheticKind::kGrid &&
      kind != SyntheticKind::kManhattan) {
    return Fail(error, "kind must be sphere, grid or manhattan (got " +
                           std::to_string(static_cast<int>(kind)) + ")");
  }
  if (poses < 2) {
    return Fail(error, "poses must be at least 2 (got " + std::to_string(poses) + ")");
  }
  if (poses > kMaxPoses) {
    return Fail(error, "poses must be at most " + std::to_string(kMaxPoses) + " (got " +
                           std::to_string(poses) + ")");
  }
  if (!std::isfinite(noise_translation) || noise_translation < 0.0) {
    return Fail(error, "noise_translation must be finite and >= 0 metres (got " +
                           Str(noise_translation) + ")");
  }
  if (!std::isfinite(noise_rotation) || noise_rotation < 0.0) {
    return Fail(error,
                "noise_rotation must be finite and >= 0 radians (got " + Str(noise_rotation) + ")");
  }
  if (!(loop_probability >= 0.0 && loop_probability <= 1.0)) {
    return Fail(error, "loop_probability must be in [0, 1] (got " + Str(loop_probability) + ")");
  }
  return true;
}

SyntheticGraph GenerateSyntheticGraph(const SyntheticGraphOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("SyntheticGraphOptions: " + error);
  switch (options.kind) {
    case SyntheticKind::kSphere:
      return Assemble(SphereSkeleton(options), options);
    case SyntheticKind::kGrid:
      return Assemble(GridSkeleton(options), options);
    case SyntheticKind::kManhattan:
      return Assemble(ManhattanSkeleton(options), options);
  }
  throw InputError("SyntheticGraphOptions: unknown kind");  // unreachable: IsValid checked it
}

}  // namespace cairn
