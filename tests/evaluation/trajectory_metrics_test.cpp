#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cairn/evaluation/trajectory_metrics.h"
#include "cairn/graph/error.h"
#include "cairn/graph/trajectory.h"
#include "common/test_data.h"

namespace cairn::evaluation {
namespace {

using Matches = std::vector<std::pair<std::size_t, std::size_t>>;

Trajectory FromStamps(const std::vector<double>& stamps) {
  Trajectory t;
  for (double s : stamps) t.push_back({s, Pose3()});
  return t;
}

// A smooth 3D trajectory: a helix with changing attitude, `n` poses at `rate` Hz from `t0`.
Trajectory Helix(std::size_t n, double rate, double t0 = 1000.0) {
  Trajectory t;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) / rate;
    StampedPose p;
    p.timestamp = t0 + s;
    p.T_world_body = Pose3::FromRotationVector(
        Eigen::Vector3d(0.3 * std::sin(0.7 * s), 0.2 * std::cos(0.4 * s), 0.5 * s),
        Eigen::Vector3d(2.0 * std::cos(0.5 * s), 1.5 * std::sin(0.5 * s), 0.3 * s));
    t.push_back(p);
  }
  return t;
}

Trajectory Transformed(const Trajectory& t, const Pose3& T, double time_shift) {
  Trajectory out = t;
  for (StampedPose& p : out) {
    p.timestamp += time_shift;
    p.T_world_body = T * p.T_world_body;
  }
  return out;
}

// associate.py, literally: all candidates, sort by (|d|, a, b), greedy, sort by a.
Matches BruteForceAssociate(const Trajectory& first, const Trajectory& second, double max_diff,
                            double offset) {
  std::vector<std::tuple<double, double, double, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < first.size(); ++i) {
    for (std::size_t j = 0; j < second.size(); ++j) {
      const double a = first[i].timestamp;
      const double b = second[j].timestamp;
      if (std::abs(a - (b + offset)) < max_diff) {
        candidates.emplace_back(std::abs(a - (b + offset)), a, b, i, j);
      }
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> used_a(first.size()), used_b(second.size());
  Matches matches;
  for (const auto& [d, a, b, i, j] : candidates) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = true;
    matches.emplace_back(i, j);
  }
  std::sort(matches.begin(), matches.end());
  return matches;
}

// ---- association ----------------------------------------------------------------------------

TEST(AssociateByTimestamp, GreedyOneToOneStrictWindow) {
  const Trajectory a = FromStamps({1.00, 1.10, 1.20, 1.30});
  const Trajectory b = FromStamps({1.005, 1.012, 1.19, 1.3125});
  // 1.00 takes 1.005 (|d| 0.005); 1.012 is then free but 1.00 is used and 1.10 is too far.
  // 1.20 <-> 1.19 (0.01); 1.30 <-> 1.3125 (0.0125).
  const Matches expected = {{0, 0}, {2, 2}, {3, 3}};
  EXPECT_EQ(AssociateByTimestamp(a, b, 0.02), expected);
  // The window is strict: |d| == max_difference is no candidate.
  EXPECT_EQ(AssociateByTimestamp(FromStamps({1.0}), FromStamps({1.5}), 0.5).size(), 0u);
  EXPECT_EQ(AssociateByTimestamp(FromStamps({1.0}), FromStamps({1.25}), 0.5).size(), 1u);
  // Offset is added to the second trajectory's stamps.
  const Matches shifted = AssociateByTimestamp(a, FromStamps({11.0, 11.1, 11.2}), 0.02, -10.0);
  EXPECT_EQ(shifted, (Matches{{0, 0}, {1, 1}, {2, 2}}));
}

TEST(AssociateByTimestamp, TiesGoToTheEarlierStamp) {
  // b = 1.05 is exactly between a = 1.0 and a = 1.1 (in binary, as the tool computes |d|).
  const Trajectory a = FromStamps({1.0, 1.1});
  const Trajectory b = FromStamps({1.05});
  const Matches m = AssociateByTimestamp(a, b, 0.2);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m, BruteForceAssociate(a, b, 0.2, 0.0));
}

TEST(AssociateByTimestamp, MatchesBruteForceOnRandomStamps) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> jitter(-0.012, 0.012);
  std::uniform_real_distribution<double> gap(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> sa, sb;
    double ta = 1305031102.0, tb = 1305031102.0;
    for (int k = 0; k < 400; ++k) {
      ta += 0.01 + (gap(rng) < 0.02 ? 0.2 : 0.0);
      sa.push_back(ta);
    }
    for (int k = 0; k < 150; ++k) {
      tb += 0.033 + jitter(rng) * 0.1;
      sb.push_back(tb + jitter(rng));
    }
    std::sort(sb.begin(), sb.end());
    sb.erase(std::unique(sb.begin(), sb.end()), sb.end());
    const Trajectory a = FromStamps(sa), b = FromStamps(sb);
    const double offset = trial % 2 == 0 ? 0.0 : 0.004;
    EXPECT_EQ(AssociateByTimestamp(a, b, 0.02, offset), BruteForceAssociate(a, b, 0.02, offset));
    EXPECT_EQ(AssociateByTimestamp(b, a, 0.015, offset), BruteForceAssociate(b, a, 0.015, offset));
  }
}

TEST(AssociateByTimestamp, RejectsUnsortedInput) {
  EXPECT_THROW(AssociateByTimestamp(FromStamps({2.0, 1.0}), FromStamps({1.0})), InputError);
}

// ---- statistics -----------------------------------------------------------------------------

TEST(ErrorStatistics, NumpyConventions) {
  const ErrorStatistics s = ComputeErrorStatistics({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);  // mean of the two middle values
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(ComputeErrorStatistics({5.0, 1.0, 3.0}).median, 3.0);
  EXPECT_EQ(ComputeErrorStatistics({}).count, 0u);
}

// ---- ATE ------------------------------------------------------------------------------------

TEST(Ate, RigidlyTransformedAndTimeShiftedCopyHasZeroError) {
  const Trajectory gt = Helix(600, 100.0);
  const Pose3 T_est_gt =
      Pose3::FromRotationVector(Eigen::Vector3d(0.4, -1.2, 2.0), Eigen::Vector3d(5, -3, 1));
  // Small shift: associated within the default window.
  const Trajectory est = Transformed(gt, T_est_gt, 0.004);
  const AteResult r = ComputeAte(gt, est);
  EXPECT_EQ(r.error.count, gt.size());
  EXPECT_LT(r.error.rmse, 1e-9);
  EXPECT_LT(r.error.max, 1e-9);
  const Pose3 should_be_identity = r.T_gt_est * T_est_gt;
  EXPECT_LT(should_be_identity.angle(), 1e-9);
  EXPECT_LT(should_be_identity.translation.norm(), 1e-9);
  for (std::size_t k = 0; k < r.aligned_estimate.size(); ++k) {
    const Pose3 d =
        r.matched_groundtruth[k].T_world_body.inverse() * r.aligned_estimate[k].T_world_body;
    EXPECT_LT(d.angle(), 1e-9);
  }

  // A large shift, undone by --offset; and a scaled estimate, undone by --scale.
  Trajectory far = Transformed(gt, T_est_gt, 100.0);
  for (StampedPose& p : far) p.T_world_body.translation *= 0.25;
  AteOptions options;
  options.offset = -100.0;
  options.scale = 4.0;
  const AteResult shifted = ComputeAte(gt, far, options);
  EXPECT_EQ(shifted.error.count, gt.size());
  EXPECT_LT(shifted.error.rmse, 1e-9);
  EXPECT_THROW(ComputeAte(gt, Transformed(gt, T_est_gt, 100.0)), InputError);  // no overlap
}

TEST(Ate, ErrorThatNoRigidMotionCanRemoveGivesKnownRmse) {
  // Ground-truth points come in pairs q, -q (centroid 0); the estimate displaces both points of
  // pair j by s_j * h along z, s_j = +1, -1, +1, ... Then sum_i s_i d_i = 0 and sum_i s_i = 0, so
  // the cross-covariance equals that of the ground truth with itself: the optimal alignment is
  // exactly the identity and every error is exactly h.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const double h = 0.05;
  Trajectory gt, est;
  const Pose3 T_est_gt =
      Pose3::FromRotationVector(Eigen::Vector3d(-0.3, 0.9, 0.2), Eigen::Vector3d(1, 2, 3));
  for (int j = 0; j < 200; ++j) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    const double s = j % 2 == 0 ? 1.0 : -1.0;
    for (const Eigen::Vector3d& p : {q, Eigen::Vector3d(-q)}) {
      const double stamp = 10.0 + 0.1 * static_cast<double>(gt.size());
      gt.push_back({stamp, Pose3(Eigen::Quaterniond::Identity(), p)});
      const Eigen::Vector3d displaced = p + Eigen::Vector3d(0, 0, s * h);
      est.push_back({stamp, Pose3(Eigen::Quaterniond::Identity(), T_est_gt * displaced)});
    }
  }
  const AteResult r = ComputeAte(gt, est);
  EXPECT_EQ(r.error.count, 400u);
  EXPECT_NEAR(r.error.rmse, h, 1e-12);
  EXPECT_NEAR(r.error.mean, h, 1e-12);
  EXPECT_NEAR(r.error.median, h, 1e-12);
  EXPECT_NEAR(r.error.min, h, 1e-12);
  EXPECT_NEAR(r.error.max, h, 1e-12);
  EXPECT_NEAR(r.error.std, 0.0, 1e-9);
}

TEST(Ate, FewerThanTwoPairsIsAnError) {
  EXPECT_THROW(ComputeAte(Helix(10, 10.0), Helix(1, 10.0)), InputError);
}

// Eigen::umeyama (no scaling) must be the closed form evaluate_ate.py uses:
// W = sum m~ d~^T, SVD(W^T) = U S V^T, S = diag(1,1,-1) if det(U) det(V^T) < 0.
TEST(Ate, UmeyamaEqualsTheTumHornSolution) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int count = 5 + trial;
    Eigen::Matrix3Xd model(3, count), data(3, count);
    const bool planar = trial % 3 == 0;  // degenerate case where the reflection fix matters
    const Pose3 T =
        Pose3::FromRotationVector(Eigen::Vector3d(n(rng), n(rng), n(rng)), Eigen::Vector3d::Zero());
    for (int k = 0; k < count; ++k) {
      model.col(k) = Eigen::Vector3d(n(rng), n(rng), planar ? 0.0 : n(rng));
      data.col(k) = T * model.col(k) + Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.3;
    }
    const Eigen::Vector3d mm = model.rowwise().mean(), dm = data.rowwise().mean();
    Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
    for (int k = 0; k < count; ++k) W += (model.col(k) - mm) * (data.col(k) - dm).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(W.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
    if (svd.matrixU().determinant() * svd.matrixV().transpose().determinant() < 0) S(2, 2) = -1;
    const Eigen::Matrix3d R_tum = svd.matrixU() * S * svd.matrixV().transpose();
    const Eigen::Vector3d t_tum = dm - R_tum * mm;

    const Eigen::Matrix4d T_eigen = Eigen::umeyama(model, data, false);
    EXPECT_LT((T_eigen.topLeftCorner<3, 3>() - R_tum).norm(), 1e-10) << "trial " << trial;
    EXPECT_LT((T_eigen.topRightCorner<3, 1>() - t_tum).norm(), 1e-10) << "trial " << trial;
    const double det = T_eigen.topLeftCorner<3, 3>().determinant();
    EXPECT_NEAR(det, 1.0, 1e-12);
  }
}

// ---- RPE ------------------------------------------------------------------------------------

TEST(Rpe, ExactCopyAndRigidlyMovedCopyHaveZeroError) {
  const Trajectory gt = Helix(900, 100.0);
  Trajectory est;  // every third ground-truth pose (33 Hz)
  for (std::size_t k = 0; k < gt.size(); k += 3) est.push_back(gt[k]);
  for (const Trajectory& e : {est, Transformed(est,
                                               Pose3::FromRotationVector(Eigen::Vector3d(1, 2, 3),
                                                                         Eigen::Vector3d(-4, 5, 6)),
                                               0.0)}) {
    const RpeResult r = ComputeRpe(gt, e);
    EXPECT_GT(r.pairs, 200u);
    EXPECT_LT(r.translation.max, 1e-9);
    EXPECT_LT(r.rotation_deg.max, 1e-5);  // arccos near 1 amplifies rounding
  }
  const RpeResult self = ComputeRpe(gt, gt);
  EXPECT_LT(self.translation.max, 1e-12);
}

TEST(Rpe, KnownVelocityErrorAndPairCounts) {
  // Straight line: ground truth 1.0 m/s, estimate 1.1 m/s -> 0.1 m error per second of motion.
  Trajectory gt, est;
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.01 * k;
    gt.push_back({t, Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(t, 0, 0))});
  }
  for (int k = 0; k < 100; ++k) {
    const double t = 0.1 * k;
    est.push_back({t, Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.1 * t, 0, 0))});
  }
  RpeOptions options;  // 1 s
  RpeResult r = ComputeRpe(gt, est, options);
  // i = 0..88 have j = i + 10 < 99; i = 89..99 get j = 99 (the last index) and are dropped.
  EXPECT_EQ(r.pairs, 89u);
  EXPECT_NEAR(r.translation.rmse, 0.1, 1e-9);
  EXPECT_NEAR(r.translation.min, 0.1, 1e-9);
  EXPECT_NEAR(r.rotation_deg.max, 0.0, 1e-12);

  options.unit = RpeOptions::Unit::kFrames;
  r = ComputeRpe(gt, est, options);
  EXPECT_EQ(r.pairs, 98u);  // i = 0..97; i = 98 and 99 map to j = 99
  EXPECT_NEAR(r.translation.mean, 0.01, 1e-9);

  options.unit = RpeOptions::Unit::kMeters;
  options.delta = 1.1;  // the estimate's path length: 1.1 m per second
  r = ComputeRpe(gt, est, options);
  EXPECT_NEAR(r.translation.median, 0.1, 1e-9);

  options.scale = 1.0 / 1.1;  // undoes the estimate's scale
  r = ComputeRpe(gt, est, options);
  EXPECT_LT(r.translation.max, 1e-12);

  options = RpeOptions();
  options.max_pairs = 10;
  r = ComputeRpe(gt, est, options);
  EXPECT_EQ(r.pairs, 10u);  // evenly spaced subset
  EXPECT_TRUE(std::is_sorted(r.timestamps.begin(), r.timestamps.end()));

  options = RpeOptions();
  options.fixed_delta = false;
  const Trajectory small_est(est.begin(), est.begin() + 50);
  EXPECT_EQ(ComputeRpe(gt, small_est, options).pairs, 2500u);  // N < sqrt(10000): all N^2 pairs
  EXPECT_EQ(ComputeRpe(gt, est, options).pairs, 10000u);       // N = 100: max_pairs of them
}

TEST(Rpe, RotationUnitsAndGroundTruthGaps) {
  const Trajectory gt = Helix(2000, 100.0);
  const Trajectory est = Helix(600, 30.0);
  RpeOptions deg;
  deg.unit = RpeOptions::Unit::kDegrees;
  deg.delta = 20.0;
  RpeOptions rad = deg;
  rad.unit = RpeOptions::Unit::kRadians;
  rad.delta = 20.0 * M_PI / 180.0;
  const RpeResult a = ComputeRpe(gt, est, deg);
  const RpeResult b = ComputeRpe(gt, est, rad);
  EXPECT_EQ(a.pairs, b.pairs);

  // Remove 1 s of ground truth: estimate poses there (farther than 2 x 0.01 s from any GT stamp)
  // are not evaluated.
  Trajectory holey;
  for (const StampedPose& p : gt) {
    if (p.timestamp < 1005.0 || p.timestamp > 1006.0) holey.push_back(p);
  }
  const RpeResult full = ComputeRpe(gt, est);
  const RpeResult gap = ComputeRpe(holey, est);
  EXPECT_LT(gap.pairs, full.pairs);
  for (double t : gap.timestamps) EXPECT_FALSE(t > 1005.02 && t < 1005.98) << t;
}

TEST(Rpe, BadInputIsAnError) {
  const Trajectory gt = Helix(100, 100.0);
  EXPECT_THROW(ComputeRpe(gt, Helix(1, 10.0)), InputError);
  EXPECT_THROW(ComputeRpe(Helix(1, 10.0), gt), InputError);
  RpeOptions options;
  options.delta = 100.0;  // longer than the trajectory: every j is the last index
  EXPECT_THROW(ComputeRpe(gt, gt, options), InputError);
  options.delta = -1.0;
  EXPECT_THROW(ComputeRpe(gt, gt, options), InputError);
  EXPECT_THROW(ComputeRpe(gt, Helix(100, 100.0, 5000.0)), InputError);  // no time overlap
}

// ---- shared TUM data: figures of REFERENCE.md section 3 ---------------------------------------

std::string Fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

const char* kTrajectories = "rgbd/trajectories/";

Trajectory ReadShared(const std::string& relative, DuplicateTimestamps duplicates) {
  return ReadTumTrajectory(test::SharedFile(kTrajectories + relative).string(), {duplicates});
}

TEST(TumRegression, OrbSlamFr2DeskMatchesEvaluateAteAndRpe) {
  CAIRN_REQUIRE_SHARED("rgbd/trajectories/orbslam_estimate_fr2_desk/fr2_desk_ORB.txt");
  CAIRN_REQUIRE_SHARED("rgbd/trajectories/groundtruth/rgbd_dataset_freiburg2_desk-groundtruth.txt");
  for (DuplicateTimestamps policy :
       {DuplicateTimestamps::kKeepLast, DuplicateTimestamps::kKeepFirst}) {
    const Trajectory gt =
        ReadShared("groundtruth/rgbd_dataset_freiburg2_desk-groundtruth.txt", policy);
    const Trajectory est =
        ReadShared("orbslam_estimate_fr2_desk/fr2_desk_ORB.txt", DuplicateTimestamps::kError);
    const AteResult ate = ComputeAte(gt, est);
    EXPECT_EQ(ate.error.count, 2223u);
    EXPECT_NEAR(ate.error.rmse, 0.008144, 1e-6);
    EXPECT_NEAR(ate.error.mean, 0.007514, 1e-6);
    EXPECT_NEAR(ate.error.median, 0.007432, 1e-6);
    EXPECT_NEAR(ate.error.std, 0.003140, 1e-6);
    EXPECT_NEAR(ate.error.min, 0.000332, 1e-6);
    EXPECT_NEAR(ate.error.max, 0.024329, 1e-6);
    // The printed digits of evaluate_ate.py --verbose, exactly.
    EXPECT_EQ(Fixed(ate.error.rmse, 6), "0.008144");
    EXPECT_EQ(Fixed(ate.error.mean, 6), "0.007514");
    EXPECT_EQ(Fixed(ate.error.median, 6), "0.007432");
    EXPECT_EQ(Fixed(ate.error.std, 6), "0.003140");
    EXPECT_EQ(Fixed(ate.error.min, 6), "0.000332");
    EXPECT_EQ(Fixed(ate.error.max, 6), "0.024329");

    const RpeResult rpe = ComputeRpe(gt, est);
    EXPECT_EQ(rpe.pairs, 1998u);
    EXPECT_EQ(Fixed(rpe.translation.rmse, 6), "0.007161");
    EXPECT_EQ(Fixed(rpe.translation.mean, 6), "0.006502");
    EXPECT_EQ(Fixed(rpe.rotation_deg.rmse, 4), "0.4550");
    EXPECT_EQ(Fixed(rpe.rotation_deg.mean, 4), "0.4016");
  }
}

struct RegressionRow {
  const char* sequence;  // freiburgX_Y
  std::size_t ate_pairs;
  double ate_rmse;
  std::size_t rpe_pairs;
  double rpe_trans_rmse;
  double rpe_rot_rmse_deg;
};

// REFERENCE.md section 3, rgbdslam example estimates (TUM rule ATE; RPE --fixed_delta 1 s).
const RegressionRow kRgbdslamRows[] = {
    {"freiburg1_xyz", 786, 0.013473, 753, 0.021217, 0.9345},
    {"freiburg1_desk", 574, 0.025831, 542, 0.033252, 1.5992},
    {"freiburg1_desk2", 606, 0.042558, 575, 0.054410, 2.6226},
    {"freiburg1_room", 1332, 0.101165, 1301, 0.095368, 3.1566},
    {"freiburg1_360", 745, 0.070789, 716, 0.088942, 3.4152},
    {"freiburg1_floor", 1193, 0.035169, 1137, 0.020076, 1.1894},
    {"freiburg1_rpy", 683, 0.028738, 649, 0.045952, 2.7358},
    {"freiburg1_plant", 1107, 0.061407, 1071, 0.061520, 3.0531},
    {"freiburg1_teddy", 1394, 0.110657, 1362, 0.088100, 5.0061},
    {"freiburg2_xyz", 3575, 0.026112, 3544, 0.006094, 0.3594},
    {"freiburg2_desk", 2201, 0.095053, 1981, 0.016701, 0.6607},
    {"freiburg2_360_kidnap", 1283, 3.936454, 1252, 2.294090, 35.8977},
    {"freiburg2_large_no_loop", 649, 2.684838, 585, 0.561828, 6.9874},
    {"freiburg2_large_with_loop", 1229, 46.998350, 1124, 5.805409, 15.9765},
    {"freiburg2_pioneer_360", 959, 0.916777, 947, 0.282308, 5.4669},
    {"freiburg2_pioneer_slam", 2428, 1.569330, 2365, 0.266430, 5.4608},
};

void CheckRow(const RegressionRow& row, DuplicateTimestamps policy, double expected_rot_rmse) {
  SCOPED_TRACE(row.sequence);
  const std::string gt_file =
      std::string("groundtruth/rgbd_dataset_") + row.sequence + "-groundtruth.txt";
  const std::string est_file = std::string("rgbdslam_estimates/") + row.sequence + "-rgbdslam.txt";
  const Trajectory gt = ReadShared(gt_file, policy);
  const Trajectory est = ReadShared(est_file, DuplicateTimestamps::kError);

  const AteResult ate = ComputeAte(gt, est);
  EXPECT_EQ(ate.error.count, row.ate_pairs);
  EXPECT_NEAR(ate.error.rmse, row.ate_rmse, 1e-6);
  EXPECT_EQ(Fixed(ate.error.rmse, 6), Fixed(row.ate_rmse, 6));

  const RpeResult rpe = ComputeRpe(gt, est);
  EXPECT_EQ(rpe.pairs, row.rpe_pairs);
  EXPECT_NEAR(rpe.translation.rmse, row.rpe_trans_rmse, 1e-6);
  EXPECT_EQ(Fixed(rpe.translation.rmse, 6), Fixed(row.rpe_trans_rmse, 6));
  EXPECT_NEAR(rpe.rotation_deg.rmse, expected_rot_rmse, 1e-4);
  EXPECT_EQ(Fixed(rpe.rotation_deg.rmse, 4), Fixed(expected_rot_rmse, 4));
}

// The reference figures were measured with a reader that keeps the FIRST of two poses with the
// same timestamp: under that rule every row reproduces to the printed digits.
TEST(TumRegression, RgbdslamTableKeepFirstDuplicate) {
  CAIRN_REQUIRE_SHARED("rgbd/trajectories/rgbdslam_estimates/freiburg1_xyz-rgbdslam.txt");
  for (const RegressionRow& row : kRgbdslamRows) {
    CheckRow(row, DuplicateTimestamps::kKeepFirst, row.rpe_rot_rmse_deg);
  }
}

// The TUM tools themselves read files into a dict, so the LATER pose of a repeated timestamp
// wins. That changes exactly one printed figure of the table: fr2/xyz's ground truth repeats
// 1311867261.6641 (lines 27491/27492, 0.15 deg apart), and three 1 s pairs use that stamp, so the
// rotational RPE RMSE is 0.3592 deg under the tool's rule, not the table's 0.3594.
TEST(TumRegression, RgbdslamTableTumToolDuplicateRule) {
  CAIRN_REQUIRE_SHARED("rgbd/trajectories/rgbdslam_estimates/freiburg1_xyz-rgbdslam.txt");
  for (const RegressionRow& row : kRgbdslamRows) {
    const bool fr2_xyz = std::string(row.sequence) == "freiburg2_xyz";
    CheckRow(row, DuplicateTimestamps::kKeepLast, fr2_xyz ? 0.3592 : row.rpe_rot_rmse_deg);
  }
}

TEST(TumRegression, EvaluatesThe3500PosesOfFr2Xyz) {
  CAIRN_REQUIRE_SHARED("rgbd/trajectories/rgbdslam_estimates/freiburg2_xyz-rgbdslam.txt");
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const Trajectory gt = ReadShared("groundtruth/rgbd_dataset_freiburg2_xyz-groundtruth.txt",
                                   DuplicateTimestamps::kKeepLast);
  const Trajectory est =
      ReadShared("rgbdslam_estimates/freiburg2_xyz-rgbdslam.txt", DuplicateTimestamps::kError);
  const auto t1 = Clock::now();
  const AteResult ate = ComputeAte(gt, est);
  const auto t2 = Clock::now();
  const RpeResult rpe = ComputeRpe(gt, est);
  const auto t3 = Clock::now();
  auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  std::printf(
      "fr2/xyz: %zu GT + %zu estimate poses: read %.1f ms, ATE (%zu pairs) %.1f ms, "
      "RPE (%zu pairs) %.1f ms\n",
      gt.size(), est.size(), ms(t0, t1), ate.error.count, ms(t1, t2), rpe.pairs, ms(t2, t3));
  EXPECT_GT(ate.error.count, 3000u);
  EXPECT_GT(rpe.pairs, 1000u);
}

}  // namespace
}  // namespace cairn::evaluation
