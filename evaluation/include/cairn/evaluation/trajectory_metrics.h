#pragma once
// Trajectory accuracy metrics of the TUM RGB-D benchmark: absolute trajectory error (ATE) and
// relative pose error (RPE), over poses paired by timestamp (graph/timestamp_association.h).
//
// The rules are those of the TUM benchmark tools (rgbd_benchmark_tools: associate.py,
// evaluate_ate.py, evaluate_rpe.py), reproduced exactly, so numbers can be compared with
// published TUM figures. The only intended difference: where the Python tools draw random
// samples (RPE with more pairs than max_pairs), Cairn takes a deterministic, evenly spaced subset.
//
// Units: timestamps in seconds, lengths in metres, angles as stated per field.
// Frames: both trajectories hold T_world_body; the estimate's world frame may differ from the
// ground truth's (ATE aligns it; RPE is invariant to it).

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cairn/graph/pose.h"
#include "cairn/graph/timestamp_association.h"
#include "cairn/graph/trajectory.h"

namespace cairn::evaluation {

// Summary statistics of a set of errors (numpy conventions: median of an even count is the mean
// of the two middle values; std is the population standard deviation, numpy.std).
struct ErrorStatistics {
  std::size_t count = 0;
  double rmse = 0.0;  // sqrt(sum e^2 / n)
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
};

// Statistics of `errors`; all zero for an empty vector.
ErrorStatistics ComputeErrorStatistics(const std::vector<double>& errors);

struct AteOptions {
  double max_difference = 0.02;  // s, association window (associate.py --max_difference)
  double offset = 0.0;           // s, added to the estimate's timestamps
  double scale = 1.0;            // fixed factor on the estimate's positions (not estimated)
};

struct AteResult {
  ErrorStatistics error;  // metres, over the matched pairs
  // Rigid alignment (rotation + translation, no scale) mapping the scaled estimate's positions
  // into the ground-truth world: p_gt ~= T_gt_est * (scale * p_est).
  Pose3 T_gt_est;
  std::vector<double> timestamps;  // ground-truth stamp of each matched pair, increasing
  std::vector<double> errors;      // m, |T_gt_est * scale * p_est - p_gt| per pair
  Trajectory aligned_estimate;     // matched estimate poses, scaled and aligned
                                   //   (T_gt_est * [scale t, R]); estimate timestamps
  Trajectory matched_groundtruth;  // the ground-truth pose of each pair
  std::vector<std::pair<std::size_t, std::size_t>> matches;  // (gt index, est index) per pair
};

// Absolute trajectory error as in TUM's evaluate_ate.py: associates the stamps
// (AssociateByTimestamp(groundtruth, estimate, max_difference, offset)), aligns the estimate's
// positions onto the ground truth's by the closed-form least-squares rigid transform
// (Horn / Umeyama with reflection handling, over all pairs) and reports the position error of
// every pair. Only positions are used; rotation errors are not part of ATE.
// Throws InputError if fewer than 2 pairs match, or if options are invalid.
AteResult ComputeAte(const Trajectory& groundtruth, const Trajectory& estimate,
                     const AteOptions& options = {});

struct RpeOptions {
  enum class Unit {
    kSeconds,  // delta is a time span (timestamps)
    kMeters,   // delta is a path length along the estimate
    kRadians,  // delta is an accumulated rotation angle along the estimate
    kDegrees,  // the same, in degrees
    kFrames,   // delta is a number of poses
  };
  double delta = 1.0;
  Unit unit = Unit::kSeconds;
  // true: evaluate only pairs (i, j) separated by `delta` (evaluate_rpe.py --fixed_delta; the
  // TUM "drift per second" is delta 1, kSeconds). false: all pairs (i, j) of the estimate,
  // including i == j, when N < sqrt(max_pairs), else a subset of max_pairs pairs.
  bool fixed_delta = true;
  // At most this many pairs are evaluated (0 = no limit). If more qualify, a deterministic,
  // evenly spaced subset is taken; the Python tool samples randomly (random.seed(0)), so only in
  // that case do Cairn's numbers differ from it.
  std::size_t max_pairs = 10000;
  double offset = 0.0;  // s, added to the estimate's timestamps
  double scale = 1.0;   // factor on the estimate's relative translations
};

// The unit's short name, as the command-line tools take it: s, m, rad, deg or f.
const char* ToString(RpeOptions::Unit unit);
// The unit of a short name (ToString); nullopt for any other text.
std::optional<RpeOptions::Unit> RpeUnitFromString(const std::string& text);

struct RpeResult {
  ErrorStatistics translation;              // metres
  ErrorStatistics rotation_deg;             // degrees
  std::size_t pairs = 0;                    // evaluated pose pairs
  std::vector<double> timestamps;           // estimate stamp of the first pose i of each pair
  std::vector<double> translation_errors;   // m, per pair
  std::vector<double> rotation_errors_deg;  // deg, per pair
};

// Relative pose error as in TUM's evaluate_rpe.py. Pairs (i, j) index the estimate P; with
// fixed_delta, j is the index whose "position" (timestamp, accumulated path length, accumulated
// rotation or index, per unit) is nearest to position(i) + delta, and the pair is dropped if j is
// the last index. For each pose of a pair the nearest ground-truth stamp Q (to the estimate stamp
// + offset) is found; the pair is dropped if either is farther than 2x the median ground-truth
// sampling interval. Error E = (P_j^-1 P_i)^-1 (Q_j^-1 Q_i) with P's translation scaled;
// translation error |trans(E)|, rotation error arccos(clamp((trace(R_E) - 1) / 2, -1, 1)).
// Throws InputError if the trajectories do not overlap, fewer than 2 pairs remain, or options are
// invalid (delta <= 0 with fixed_delta, ground truth with fewer than 2 poses).
RpeResult ComputeRpe(const Trajectory& groundtruth, const Trajectory& estimate,
                     const RpeOptions& options = {});

}  // namespace cairn::evaluation
