#include "cairn/evaluation/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include <Eigen/Geometry>

#include "cairn/graph/error.h"

namespace cairn::evaluation {
namespace {

void CheckFinite(double value, const char* name) {
  if (!std::isfinite(value)) throw InputError(std::string(name) + " must be finite");
}

// Nearest element of the sorted `values` to `t`, found exactly as evaluate_rpe.py's
// find_closest_index does: a bisection that keeps the best of the midpoints it visits (the
// first visited wins a tie). Both neighbours of t's insertion point are always visited, so the
// result is a nearest element; the rule only matters for ties.
std::size_t FindClosestIndex(const std::vector<double>& values, double t) {
  std::size_t begin = 0;
  std::size_t end = values.size();
  std::size_t best = 0;
  double difference = std::abs(values[0] - t);
  while (begin < end) {
    const std::size_t middle = (begin + end) / 2;
    const double d = std::abs(values[middle] - t);
    if (d < difference) {
      difference = d;
      best = middle;
    }
    if (t == values[middle]) return middle;
    if (values[middle] > t) {
      end = middle;
    } else {
      begin = middle + 1;
    }
  }
  return best;
}

// Median as numpy.median: mean of the two middle values for an even count. Reorders `values`.
double Median(std::vector<double>* values) {
  const std::size_t n = values->size();
  if (n == 0) return 0.0;
  const std::size_t half = n / 2;
  std::nth_element(values->begin(), values->begin() + static_cast<std::ptrdiff_t>(half),
                   values->end());
  const double upper = (*values)[half];
  if (n % 2 == 1) return upper;
  const double lower =
      *std::max_element(values->begin(), values->begin() + static_cast<std::ptrdiff_t>(half));
  return 0.5 * (lower + upper);
}

// Rotation angle (radians) of a rotation matrix by the trace formula of evaluate_rpe.py.
double TraceAngle(const Eigen::Matrix3d& rotation) {
  const double c = (rotation.trace() - 1.0) / 2.0;
  return std::acos(std::min(1.0, std::max(-1.0, c)));
}

// Rigid transforms as (R, t) matrices, which is what the TUM tool computes with.
struct RigidMatrix {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

RigidMatrix ToMatrix(const Pose3& pose) { return {pose.rotation_matrix(), pose.translation}; }

// a^-1 * b for rigid transforms (TUM's ominus(a, b)).
RigidMatrix Ominus(const RigidMatrix& a, const RigidMatrix& b) {
  const Eigen::Matrix3d a_rt = a.R.transpose();
  return {a_rt * b.R, a_rt * (b.t - a.t)};
}

// Evenly spaced subset of `count` indices out of [0, total): floor(k * total / count).
std::vector<std::size_t> EvenlySpaced(std::size_t total, std::size_t count) {
  std::vector<std::size_t> indices;
  indices.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const long double position =
        static_cast<long double>(k) * static_cast<long double>(total) / count;
    indices.push_back(std::min(total - 1, static_cast<std::size_t>(position)));
  }
  return indices;
}

}  // namespace

ErrorStatistics ComputeErrorStatistics(const std::vector<double>& errors) {
  ErrorStatistics s;
  s.count = errors.size();
  if (errors.empty()) return s;
  const double n = static_cast<double>(errors.size());
  double sum = 0.0;
  double sum_squares = 0.0;
  s.min = errors.front();
  s.max = errors.front();
  for (double e : errors) {
    sum += e;
    sum_squares += e * e;
    s.min = std::min(s.min, e);
    s.max = std::max(s.max, e);
  }
  s.rmse = std::sqrt(sum_squares / n);
  s.mean = sum / n;
  double sum_deviation = 0.0;
  for (double e : errors) sum_deviation += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(sum_deviation / n);
  std::vector<double> copy = errors;
  s.median = Median(&copy);
  return s;
}

AteResult ComputeAte(const Trajectory& groundtruth, const Trajectory& estimate,
                     const AteOptions& options) {
  CheckFinite(options.scale, "ComputeAte: scale");
  if (!(options.max_difference > 0.0)) {
    throw InputError("ComputeAte: max_difference must be positive");
  }
  AteResult result;
  result.matches =
      AssociateByTimestamp(groundtruth, estimate, options.max_difference, options.offset);
  const std::size_t n = result.matches.size();
  if (n < 2) {
    throw InputError("ATE: only " + std::to_string(n) +
                     " timestamp pair(s) match between ground truth and estimate within " +
                     std::to_string(options.max_difference) +
                     " s (need at least 2); are they the same sequence, is --offset right?");
  }

  Eigen::Matrix3Xd est_points(3, n);
  Eigen::Matrix3Xd gt_points(3, n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto [i, j] = result.matches[k];
    gt_points.col(static_cast<Eigen::Index>(k)) = groundtruth[i].T_world_body.translation;
    est_points.col(static_cast<Eigen::Index>(k)) =
        options.scale * estimate[j].T_world_body.translation;
  }
  // Closed-form rigid alignment of the estimate onto the ground truth. Eigen's Umeyama (no
  // scaling) is Horn's SVD solution that evaluate_ate.py uses: SVD of sum d~ m~^T, reflection
  // fixed by S = diag(1, 1, -1) when det(U) det(V) < 0, R = U S V^T, t = mean(d) - R mean(m).
  const Eigen::Matrix4d T = Eigen::umeyama(est_points, gt_points, /*with_scaling=*/false);
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = T.topRightCorner<3, 1>();
  Eigen::Quaterniond q_align(R);
  q_align.normalize();
  result.T_gt_est = Pose3(q_align, t);

  result.timestamps.reserve(n);
  result.errors.reserve(n);
  result.aligned_estimate.reserve(n);
  result.matched_groundtruth.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto [i, j] = result.matches[k];
    const Eigen::Vector3d aligned = R * est_points.col(static_cast<Eigen::Index>(k)) + t;
    result.timestamps.push_back(groundtruth[i].timestamp);
    result.errors.push_back((aligned - gt_points.col(static_cast<Eigen::Index>(k))).norm());
    StampedPose pose;
    pose.timestamp = estimate[j].timestamp;
    Eigen::Quaterniond q = q_align * estimate[j].T_world_body.rotation;
    q.normalize();
    pose.T_world_body = Pose3(q, aligned);
    result.aligned_estimate.push_back(pose);
    result.matched_groundtruth.push_back(groundtruth[i]);
  }
  result.error = ComputeErrorStatistics(result.errors);
  return result;
}

RpeResult ComputeRpe(const Trajectory& groundtruth, const Trajectory& estimate,
                     const RpeOptions& options) {
  CheckFinite(options.offset, "ComputeRpe: offset");
  CheckFinite(options.scale, "ComputeRpe: scale");
  if (options.fixed_delta && !(options.delta > 0.0 && std::isfinite(options.delta))) {
    throw InputError("RPE: delta must be positive and finite");
  }
  if (groundtruth.size() < 2) throw InputError("RPE: the ground truth needs at least 2 poses");
  if (estimate.size() < 2) throw InputError("RPE: the estimate needs at least 2 poses");
  CheckIncreasingTimestamps(groundtruth, "RPE: ground-truth");
  CheckIncreasingTimestamps(estimate, "RPE: estimate");

  const std::size_t n_est = estimate.size();
  std::vector<double> stamps_gt(groundtruth.size());
  std::vector<double> stamps_est(n_est);
  for (std::size_t k = 0; k < groundtruth.size(); ++k) stamps_gt[k] = groundtruth[k].timestamp;
  for (std::size_t k = 0; k < n_est; ++k) stamps_est[k] = estimate[k].timestamp;

  // Overlap check of evaluate_rpe.py: the estimate stamps reached by a round trip
  // est -> nearest gt -> nearest est must include at least 2 distinct ones.
  {
    std::size_t distinct = 0;
    std::size_t first_seen = n_est;
    for (std::size_t k = 0; k < n_est && distinct < 2; ++k) {
      const double t_gt = stamps_gt[FindClosestIndex(stamps_gt, stamps_est[k] + options.offset)];
      const std::size_t back = FindClosestIndex(stamps_est, t_gt - options.offset);
      if (distinct == 0) {
        first_seen = back;
        distinct = 1;
      } else if (back != first_seen) {
        distinct = 2;
      }
    }
    if (distinct < 2) {
      throw InputError(
          "RPE: the timestamps of ground truth and estimate hardly overlap; are they the same "
          "sequence, is --offset right?");
    }
  }

  std::vector<RigidMatrix> est(n_est);
  std::vector<RigidMatrix> gt(groundtruth.size());
  for (std::size_t k = 0; k < n_est; ++k) est[k] = ToMatrix(estimate[k].T_world_body);
  for (std::size_t k = 0; k < gt.size(); ++k) gt[k] = ToMatrix(groundtruth[k].T_world_body);

  // Pairs (i, j) of estimate indices.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (!options.fixed_delta) {
    const bool all = options.max_pairs == 0 ||
                     static_cast<double>(n_est) < std::sqrt(static_cast<double>(options.max_pairs));
    if (all) {
      pairs.reserve(n_est * n_est);
      for (std::size_t i = 0; i < n_est; ++i) {
        for (std::size_t j = 0; j < n_est; ++j) pairs.emplace_back(i, j);
      }
    } else {
      // The Python tool draws max_pairs random (i, j) (with repetition); we take max_pairs
      // evenly spaced cells of the row-major N x N grid.
      const std::size_t cells = n_est * n_est;
      for (std::size_t cell : EvenlySpaced(cells, std::min(cells, options.max_pairs))) {
        pairs.emplace_back(cell / n_est, cell % n_est);
      }
    }
  } else {
    // "Position" of every estimate pose along the chosen unit.
    std::vector<double> index(n_est);
    switch (options.unit) {
      case RpeOptions::Unit::kSeconds:
        index = stamps_est;
        break;
      case RpeOptions::Unit::kFrames:
        for (std::size_t k = 0; k < n_est; ++k) index[k] = static_cast<double>(k);
        break;
      case RpeOptions::Unit::kMeters:
      case RpeOptions::Unit::kRadians:
      case RpeOptions::Unit::kDegrees: {
        const double factor = options.unit == RpeOptions::Unit::kDegrees ? 180.0 / M_PI : 1.0;
        double sum = 0.0;
        index[0] = 0.0;
        for (std::size_t k = 0; k + 1 < n_est; ++k) {
          const RigidMatrix motion = Ominus(est[k + 1], est[k]);
          sum += options.unit == RpeOptions::Unit::kMeters ? motion.t.norm()
                                                           : TraceAngle(motion.R) * factor;
          index[k + 1] = sum;
        }
        break;
      }
    }
    for (std::size_t i = 0; i < n_est; ++i) {
      const std::size_t j = FindClosestIndex(index, index[i] + options.delta);
      if (j != n_est - 1) pairs.emplace_back(i, j);
    }
    if (options.max_pairs != 0 && pairs.size() > options.max_pairs) {
      // evaluate_rpe.py: random.sample(pairs, max_pairs). Deterministic here.
      std::vector<std::pair<std::size_t, std::size_t>> subset;
      subset.reserve(options.max_pairs);
      for (std::size_t k : EvenlySpaced(pairs.size(), options.max_pairs)) {
        subset.push_back(pairs[k]);
      }
      pairs.swap(subset);
    }
  }

  // Ground-truth association per pose: nearest stamp, rejected beyond 2x the median interval.
  std::vector<double> intervals(stamps_gt.size() - 1);
  for (std::size_t k = 0; k + 1 < stamps_gt.size(); ++k) {
    intervals[k] = stamps_gt[k + 1] - stamps_gt[k];
  }
  const double gt_max_time_difference = 2.0 * Median(&intervals);
  std::vector<std::size_t> gt_of_est(n_est);
  std::vector<bool> gt_ok(n_est);
  for (std::size_t k = 0; k < n_est; ++k) {
    const double t = stamps_est[k] + options.offset;
    gt_of_est[k] = FindClosestIndex(stamps_gt, t);
    gt_ok[k] = !(std::abs(stamps_gt[gt_of_est[k]] - t) > gt_max_time_difference);
  }

  RpeResult result;
  result.timestamps.reserve(pairs.size());
  result.translation_errors.reserve(pairs.size());
  result.rotation_errors_deg.reserve(pairs.size());
  for (const auto& [i, j] : pairs) {
    if (!gt_ok[i] || !gt_ok[j]) continue;
    RigidMatrix est_motion = Ominus(est[j], est[i]);
    est_motion.t *= options.scale;
    const RigidMatrix gt_motion = Ominus(gt[gt_of_est[j]], gt[gt_of_est[i]]);
    const RigidMatrix error = Ominus(est_motion, gt_motion);
    result.timestamps.push_back(stamps_est[i]);
    result.translation_errors.push_back(error.t.norm());
    result.rotation_errors_deg.push_back(TraceAngle(error.R) * 180.0 / M_PI);
  }
  result.pairs = result.translation_errors.size();
  if (result.pairs < 2) {
    throw InputError("RPE: only " + std::to_string(result.pairs) +
                     " pose pair(s) could be evaluated (need at least 2); is delta longer than "
                     "the estimate, or the ground truth too sparse around it?");
  }
  result.translation = ComputeErrorStatistics(result.translation_errors);
  result.rotation_deg = ComputeErrorStatistics(result.rotation_errors_deg);
  return result;
}

const char* ToString(RpeOptions::Unit unit) {
  switch (unit) {
    case RpeOptions::Unit::kSeconds:
      return "s";
    case RpeOptions::Unit::kMeters:
      return "m";
    case RpeOptions::Unit::kRadians:
      return "rad";
    case RpeOptions::Unit::kDegrees:
      return "deg";
    case RpeOptions::Unit::kFrames:
      return "f";
  }
  return "?";
}

std::optional<RpeOptions::Unit> RpeUnitFromString(const std::string& text) {
  for (RpeOptions::Unit unit :
       {RpeOptions::Unit::kSeconds, RpeOptions::Unit::kMeters, RpeOptions::Unit::kRadians,
        RpeOptions::Unit::kDegrees, RpeOptions::Unit::kFrames})
    if (text == ToString(unit)) return unit;
  return std::nullopt;
}

}  // namespace cairn::evaluation
