#include "cairn/evaluation/trajectory_evaluation.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cairn::evaluation {
namespace {

// A square path and the same path shifted by 1 m in x: after alignment ATE is zero and the
// alignment's translation undoes the shift.
Trajectory Square(double dx) {
  Trajectory t;
  for (int i = 0; i < 40; ++i) {
    const double s = 0.1 * i;
    Pose3 p;
    p.translation = Eigen::Vector3d(std::cos(s) + dx, std::sin(s), 0.1 * s);
    t.push_back({s, p});
  }
  return t;
}

TEST(TrajectoryEvaluation, AteJsonHoldsStatisticsOptionsAndAlignment) {
  AteOptions options;
  const AteResult ate = ComputeAte(Square(0.0), Square(1.0), options);
  const nlohmann::json j = AteJson(ate, options, {"gt.txt", "est.txt", 40, 40, "last"});
  EXPECT_EQ(j["metric"], "ate");
  EXPECT_EQ(j["pairs"], 40u);
  EXPECT_NEAR(j["rmse"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["alignment"]["translation"][0].get<double>(), -1.0, 1e-9);
  EXPECT_EQ(j["gt"], "gt.txt");
  EXPECT_EQ(j["duplicate_stamps"], "last");
}

TEST(TrajectoryEvaluation, RpeJsonNamesItsUnitAndPairing) {
  RpeOptions options;
  options.delta = 5;
  options.unit = RpeOptions::Unit::kFrames;
  const RpeResult rpe = ComputeRpe(Square(0.0), Square(1.0), options);
  const nlohmann::json j = RpeJson(rpe, options, {"gt.txt", "est.txt", 40, 40, "first"});
  EXPECT_EQ(j["delta_unit"], "f");
  EXPECT_EQ(j["fixed_delta"], true);
  EXPECT_EQ(j["pairs"], rpe.pairs);
  EXPECT_NEAR(j["trans_rmse"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(j["translation"]["count"], rpe.pairs);
  EXPECT_EQ(RpePairingName(options), "delta 5.000 f");
  options.fixed_delta = false;
  EXPECT_EQ(RpePairingName(options), "all pairs");
}

TEST(TrajectoryEvaluation, RpeUnitNamesRoundTrip) {
  for (const char* name : {"s", "m", "rad", "deg", "f"})
    EXPECT_STREQ(ToString(*RpeUnitFromString(name)), name);
  EXPECT_FALSE(RpeUnitFromString("km"));
}

}  // namespace
}  // namespace cairn::evaluation
