#pragma once
// Deterministic synthetic benchmark pose graphs (in the spirit of g2o's create_sphere): a noisy
// graph to optimise and the ground truth it was sampled from.
//
// Kinds (all distances in metres, angles in radians, T_world_vertex poses, vertex ids 0..N-1):
//
//   kSphere (3D)    The poses wind around a sphere on a continuous spiral of turns ("rings") of
//                   R = max(3, round(sqrt(N))) poses each, from near the north pole (+z) to near
//                   the south pole. Pose i sits at azimuth 2*pi*i/R and polar angle
//                   pi*(i + R/2)/(N + R); the radius is R/(2*pi), so consecutive poses are 1 m
//                   apart at the equator (sin(polar angle) metres elsewhere). Body x is tangent to
//                   the path (direction of travel), body z points out of the sphere.
//                   Loop candidates: pose i (i >= R) to the nearest (true position) of the three
//                   poses i-R-1, i-R, i-R+1 of the previous turn around the same azimuth
//                   (N - R candidates; 2450 for N = 2500, like sphere2500).
//   kGrid (3D)      A boustrophedon walk through an s x s x s lattice with 1 m spacing, s the
//                   smallest integer with s^3 >= N: x snakes along each row, rows snake along y in
//                   each layer, layers stack along +z (the last layer may be partial). Body x
//                   points along the step to the next pose (the last pose keeps the previous
//                   heading), body z is world +z, or world +x while stepping along z. Loop
//                   candidates: pose i to each of its (up to 6) lattice neighbours visited before
//                   i-1.
//   kManhattan (2D) An Olson-style Manhattan-world random walk on a 1 m grid inside a square box
//                   of W = max(2, ceil(sqrt(N))) cells per side, starting at the origin heading +x.
//                   Each step turns +-90 degrees with probability 0.3 (or when the box forces it)
//                   and then moves 1 m forward; theta is the heading. Loop candidates: when pose i
//                   lands on a cell visited before, edges to the earliest and to the (up to) two
//                   latest earlier visits of that cell (at most 3 per pose).
//
// Edges (from < to): ConstraintKind::kOdometry between consecutive poses (i-1, i), kLoop for the
// loop candidates, each candidate kept with probability loop_probability. Edges are ordered by
// their `to` vertex, the odometry edge first. Every edge carries the same information,
// diag(1/noise_translation^2 per translation axis, 1/noise_rotation^2 per rotation axis) in the
// [translation, rotation] tangent order of pose.h; a noise of 0 gives an information of 1e6 for
// that block and exact measurements.
//
// Measurements: the true relative pose T_from_to = T_world_from^-1 * T_world_to composed with a
// sampled perturbation: translation t + dt, rotation q * Exp(dr) (2D: theta + dtheta), where dt and
// dr are zero-mean normal with standard deviation noise_translation / noise_rotation per axis.
// The `truth` graph holds the true poses and exact measurements; the `noisy` graph holds the same
// edges with noisy measurements and vertex values obtained by dead reckoning (composing the noisy
// odometry from pose 0, which equals the true pose 0). Neither graph has fixed vertices.
//
// Determinism: the output is a function of the options only. Randomness comes from
// std::mt19937_64 (fully specified by the standard) seeded from `seed`, with Cairn's own uniform
// and Box-Muller normal sampling (std::normal_distribution is implementation-defined and is not
// used), so graphs are bitwise identical across standard libraries given the same libm. The walk,
// the choice of loops and the noise use separate streams: the Manhattan path does not depend on the
// noise or on loop_probability. Cost is O(N) time and memory (100,000 sphere poses in tens of ms).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "cairn/graph/pose_graph.h"

namespace cairn {

enum class SyntheticKind { kSphere, kGrid, kManhattan };  // sphere and grid are 3D, manhattan is 2D

// "sphere", "grid", "manhattan".
const char* ToString(SyntheticKind kind);
std::optional<SyntheticKind> SyntheticKindFromString(const std::string& text);  // nullopt: unknown

struct SyntheticGraphOptions {
  SyntheticKind kind = SyntheticKind::kSphere;
  std::size_t poses = 2500;         // number of vertices N, in [2, kMaxPoses]
  double noise_translation = 0.05;  // metres, std-dev per axis of every measurement; >= 0
  double noise_rotation = 0.01;     // radians, std-dev per axis (rotation vector); >= 0
  double loop_probability = 1.0;    // probability each candidate loop closure is kept; [0, 1]
  std::uint64_t seed = 1;

  static constexpr std::size_t kMaxPoses = 50'000'000;

  // True when every field is in range; otherwise false and, if `error` is not null, a message
  // naming the field ("poses must be at least 2 (got 0)").
  bool IsValid(std::string* error) const;
};

struct SyntheticGraph {
  AnyPoseGraph noisy;  // noisy measurements, dead-reckoned vertex values
  AnyPoseGraph truth;  // the same edges with exact measurements, true vertex values
};

// Generates the graph described by `options` (see the top of this file). Throws InputError naming
// the field when !options.IsValid().
SyntheticGraph GenerateSyntheticGraph(const SyntheticGraphOptions& options);

}  // namespace cairn
