#include "cairn/frontend/rigid_ransac.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opengv/point_cloud/PointCloudAdapter.hpp>
#include <opengv/sac/Ransac.hpp>
#include <opengv/sac_problems/point_cloud/PointCloudSacProblem.hpp>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

using opengv::sac_problems::point_cloud::PointCloudSacProblem;

// A sample triangle whose smallest height is below this fraction of its longest side is treated as
// collinear: Arun's rotation about the line through it is then set by noise alone.
constexpr double kMinSampleHeightRatio = 1e-3;
// Points that spread less than this (relative to their distance from the origin) are identical.
constexpr double kIdenticalRelative = 1e-12;

bool IsCollinearTriple(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& p2) {
  const double longest = std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
  if (!(longest > 0.0)) return true;
  const double height = (p1 - p0).cross(p2 - p0).norm() / longest;
  return height <= kMinSampleHeightRatio * longest;
}

// OpenGV's point-cloud problem (threept_arun on 3 pairs, distance |p1 - T p2|) with a seeded
// generator and collinear samples rejected before Arun is run on them.
class SeededPointCloudProblem : public PointCloudSacProblem {
 public:
  SeededPointCloudProblem(adapter_t& adapter, unsigned int seed)
      : PointCloudSacProblem(adapter, /*randomSeed=*/false) {
    // The base class binds a copy of its engine at construction (seed 12345); replace the bound
    // generator so that the caller's seed decides the draws.
    rng_gen_ = std::make_shared<std::function<int()>>(
        [engine = std::mt19937(seed),
         uniform = std::uniform_int_distribution<>(0, std::numeric_limits<int>::max())]() mutable {
          return uniform(engine);
        });
  }

  bool isSampleGood(const std::vector<int>& sample) const override {
    return !IsCollinearTriple(_adapter.getPoint1(sample[0]), _adapter.getPoint1(sample[1]),
                              _adapter.getPoint1(sample[2])) &&
           !IsCollinearTriple(_adapter.getPoint2(sample[0]), _adapter.getPoint2(sample[1]),
                              _adapter.getPoint2(sample[2]));
  }
};

void CheckOptions(const RigidRansacOptions& options) {
  if (!(options.inlier_threshold_m > 0.0) || !std::isfinite(options.inlier_threshold_m))
    throw InputError("RigidRansacOptions: inlier_threshold_m must be positive, got " +
                     std::to_string(options.inlier_threshold_m));
  if (options.max_iterations < 1)
    throw InputError("RigidRansacOptions: max_iterations must be at least 1, got " +
                     std::to_string(options.max_iterations));
  if (!(options.probability > 0.0 && options.probability < 1.0))
    throw InputError("RigidRansacOptions: probability must be in (0, 1), got " +
                     std::to_string(options.probability));
}

std::vector<int> AllIndices(size_t count) {
  std::vector<int> indices(count);
  for (size_t i = 0; i < count; ++i) indices[i] = static_cast<int>(i);
  return indices;
}

struct PointSpread {
  Eigen::Vector3d mean;
  Eigen::Vector3d deviations;  // standard deviations along the principal axes, largest first
};

PointSpread SpreadOf(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& indices) {
  PointSpread spread;
  spread.mean = Eigen::Vector3d::Zero();
  for (int i : indices) spread.mean += points[i];
  spread.mean /= static_cast<double>(indices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int i : indices)
    covariance += (points[i] - spread.mean) * (points[i] - spread.mean).transpose();
  covariance /= static_cast<double>(indices.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  spread.deviations = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt().reverse();
  return spread;
}

// The rotation about the main axis of a set of points is only observable when they spread off
// that axis by more than the noise the inlier threshold admits. Empty when they do.
std::string Collinearity(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<int>& indices, const std::string& what,
                         double threshold_m) {
  const PointSpread spread = SpreadOf(points, indices);
  if (spread.deviations(0) <= kIdenticalRelative * (1.0 + spread.mean.norm()))
    return "all " + what + " are identical";
  if (spread.deviations(1) <= threshold_m)
    return what + " are collinear (" + std::to_string(spread.deviations(1)) +
           " m off their line, not above the inlier threshold), need 3 non-collinear pairs";
  return {};
}

std::string FirstNonFinitePair(const std::vector<Eigen::Vector3d>& points_a,
                               const std::vector<Eigen::Vector3d>& points_b) {
  for (size_t i = 0; i < points_a.size(); ++i) {
    if (!points_a[i].allFinite() || !points_b[i].allFinite())
      return "pair " + std::to_string(i) + " has a non-finite point";
  }
  return {};
}

// Closed-form least-squares rigid alignment (Umeyama without scale): points_a ~ T_a_b * points_b.
Pose3 AlignClosedForm(const std::vector<Eigen::Vector3d>& points_a,
                      const std::vector<Eigen::Vector3d>& points_b,
                      const std::vector<int>& indices) {
  Eigen::Matrix3Xd a(3, indices.size()), b(3, indices.size());
  for (size_t k = 0; k < indices.size(); ++k) {
    a.col(static_cast<Eigen::Index>(k)) = points_a[indices[k]];
    b.col(static_cast<Eigen::Index>(k)) = points_b[indices[k]];
  }
  const Eigen::Matrix4d T_a_b = Eigen::umeyama(b, a, /*with_scaling=*/false);
  const Eigen::Matrix3d R_a_b = T_a_b.topLeftCorner<3, 3>();
  return Pose3(Eigen::Quaterniond(R_a_b).normalized(), T_a_b.topRightCorner<3, 1>());
}

// Same rule as OpenGV's RANSAC: a pair is an inlier when |a - T_a_b b| < threshold.
std::vector<int> SelectInliers(const std::vector<Eigen::Vector3d>& points_a,
                               const std::vector<Eigen::Vector3d>& points_b, const Pose3& T_a_b,
                               double threshold_m) {
  std::vector<int> inliers;
  for (size_t i = 0; i < points_a.size(); ++i) {
    if ((points_a[i] - T_a_b * points_b[i]).norm() < threshold_m)
      inliers.push_back(static_cast<int>(i));
  }
  return inliers;
}

double InlierRmse(const std::vector<Eigen::Vector3d>& points_a,
                  const std::vector<Eigen::Vector3d>& points_b, const Pose3& T_a_b,
                  const std::vector<int>& inliers) {
  if (inliers.empty()) return 0.0;
  double sum_sq = 0.0;
  for (int i : inliers) sum_sq += (points_a[i] - T_a_b * points_b[i]).squaredNorm();
  return std::sqrt(sum_sq / static_cast<double>(inliers.size()));
}

Pose3 PoseFromOpenGv(const opengv::transformation_t& T_1_2) {
  const Eigen::Matrix3d R_1_2 = T_1_2.leftCols<3>();
  return Pose3(Eigen::Quaterniond(R_1_2).normalized(), T_1_2.col(3));
}

struct RansacHypothesis {
  bool found = false;
  Pose3 T_a_b;
  int iterations = 0;
};

RansacHypothesis RunOpenGvRansac(const std::vector<Eigen::Vector3d>& points_a,
                                 const std::vector<Eigen::Vector3d>& points_b,
                                 const RigidRansacOptions& options) {
  // OpenGV's adapter: threept_arun returns T_1_2 with points1 ~ T_1_2 * points2, so frame 1 is a.
  const opengv::points_t points1(points_a.begin(), points_a.end());
  const opengv::points_t points2(points_b.begin(), points_b.end());
  opengv::point_cloud::PointCloudAdapter adapter(points1, points2);
  opengv::sac::Ransac<PointCloudSacProblem> ransac(options.max_iterations,
                                                   options.inlier_threshold_m, options.probability);
  ransac.sac_model_ = std::make_shared<SeededPointCloudProblem>(adapter, options.random_seed);
  RansacHypothesis hypothesis;
  hypothesis.found = ransac.computeModel(/*debug_verbosity_level=*/0);
  hypothesis.iterations = ransac.iterations_;
  if (hypothesis.found) hypothesis.T_a_b = PoseFromOpenGv(ransac.model_coefficients_);
  return hypothesis;
}

RigidRansacResult Fail(RigidRansacResult result, RansacTermination termination, std::string why) {
  result.termination = termination;
  result.message = std::move(why);
  return result;
}

}  // namespace

const char* ToString(RansacTermination termination) {
  switch (termination) {
    case RansacTermination::kConverged:
      return "converged";
    case RansacTermination::kTooFewPairs:
      return "too_few_pairs";
    case RansacTermination::kNonFinitePoint:
      return "non_finite_point";
    case RansacTermination::kCollinear:
      return "collinear";
    case RansacTermination::kNoModel:
      return "no_model";
    case RansacTermination::kTooFewInliers:
      return "too_few_inliers";
  }
  return "no_model";
}

RigidRansacResult EstimateRigidTransformRansac(const std::vector<Eigen::Vector3d>& points_a,
                                               const std::vector<Eigen::Vector3d>& points_b,
                                               const RigidRansacOptions& options) {
  if (points_a.size() != points_b.size())
    throw InputError("EstimateRigidTransformRansac: " + std::to_string(points_a.size()) +
                     " points_a but " + std::to_string(points_b.size()) + " points_b");
  CheckOptions(options);

  RigidRansacResult result;
  if (points_a.size() < 3)
    return Fail(result, RansacTermination::kTooFewPairs,
                std::to_string(points_a.size()) + " pairs, need at least 3 non-collinear");
  if (std::string why = FirstNonFinitePair(points_a, points_b); !why.empty())
    return Fail(result, RansacTermination::kNonFinitePoint, why);
  const std::vector<int> all_pairs = AllIndices(points_a.size());
  for (const auto& [points, name] :
       {std::make_pair(&points_a, "points_a"), std::make_pair(&points_b, "points_b")}) {
    const std::string why = Collinearity(*points, all_pairs, name, options.inlier_threshold_m);
    if (!why.empty()) return Fail(result, RansacTermination::kCollinear, why);
  }

  const RansacHypothesis hypothesis = RunOpenGvRansac(points_a, points_b, options);
  result.iterations = hypothesis.iterations;
  if (!hypothesis.found)
    return Fail(result, RansacTermination::kNoModel,
                "RANSAC found no model from non-collinear samples");

  // Refit on the inliers until the inlier set stops changing (it usually does after one pass).
  constexpr int kMaxRefinements = 5;
  result.T_a_b = hypothesis.T_a_b;
  result.inliers = SelectInliers(points_a, points_b, result.T_a_b, options.inlier_threshold_m);
  for (int pass = 0; pass < kMaxRefinements && result.inliers.size() >= 3; ++pass) {
    const Pose3 T_a_b = AlignClosedForm(points_a, points_b, result.inliers);
    std::vector<int> inliers = SelectInliers(points_a, points_b, T_a_b, options.inlier_threshold_m);
    if (inliers.size() < result.inliers.size()) break;  // the refit made it worse: keep the last
    result.T_a_b = T_a_b;
    const bool unchanged = inliers == result.inliers;
    result.inliers = std::move(inliers);
    if (unchanged) break;
  }
  result.inlier_rmse_m = InlierRmse(points_a, points_b, result.T_a_b, result.inliers);

  const int inlier_count = static_cast<int>(result.inliers.size());
  if (inlier_count < std::max(3, options.min_inliers))
    return Fail(result, RansacTermination::kTooFewInliers,
                "too few inliers (" + std::to_string(inlier_count) + " of " +
                    std::to_string(points_a.size()) + ", need " +
                    std::to_string(std::max(3, options.min_inliers)) + ")");
  for (const auto* points : {&points_a, &points_b}) {
    const std::string why =
        Collinearity(*points, result.inliers, "the " + std::to_string(inlier_count) + " inliers",
                     options.inlier_threshold_m);
    if (!why.empty()) return Fail(result, RansacTermination::kCollinear, why);
  }
  result.termination = RansacTermination::kConverged;
  return result;
}

}  // namespace cairn
