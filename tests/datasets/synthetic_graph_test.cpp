#include "cairn/datasets/synthetic_graph.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "cairn/graph/error.h"
#include "cairn/graph/g2o_io.h"
#include "common/test_data.h"

namespace cairn {
namespace {

constexpr double kPi = 3.14159265358979323846;

SyntheticGraphOptions Options(SyntheticKind kind, std::size_t poses, std::uint64_t seed = 1) {
  SyntheticGraphOptions options;
  options.kind = kind;
  options.poses = poses;
  options.seed = seed;
  return options;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

template <class Derived>
bool SameBits(const Eigen::MatrixBase<Derived>& a, const Eigen::MatrixBase<Derived>& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!SameBits(a.derived().data()[i], b.derived().data()[i])) return false;
  }
  return true;
}

bool SameBits(const Pose3& a, const Pose3& b) {
  return SameBits(a.translation, b.translation) &&
         SameBits(a.rotation.coeffs(), b.rotation.coeffs());
}

bool SameBits(const Pose2& a, const Pose2& b) {
  return SameBits(a.translation, b.translation) && SameBits(a.theta, b.theta);
}

template <class PoseT>
bool SameBits(const BasicPoseGraph<PoseT>& a, const BasicPoseGraph<PoseT>& b) {
  if (a.vertices.size() != b.vertices.size() || a.constraints.size() != b.constraints.size() ||
      a.fixed != b.fixed) {
    return false;
  }
  for (auto ia = a.vertices.begin(), ib = b.vertices.begin(); ia != a.vertices.end(); ++ia, ++ib) {
    if (ia->first != ib->first || !SameBits(ia->second, ib->second)) return false;
  }
  for (std::size_t k = 0; k < a.constraints.size(); ++k) {
    const auto& ca = a.constraints[k];
    const auto& cb = b.constraints[k];
    if (ca.from != cb.from || ca.to != cb.to || ca.kind != cb.kind || ca.robot != cb.robot ||
        !SameBits(ca.T_from_to, cb.T_from_to) || !SameBits(ca.information, cb.information)) {
      return false;
    }
  }
  return true;
}

bool SameBits(const AnyPoseGraph& a, const AnyPoseGraph& b) {
  if (a.index() != b.index()) return false;
  if (const auto* a2 = std::get_if<PoseGraph2>(&a)) return SameBits(*a2, std::get<PoseGraph2>(b));
  return SameBits(std::get<PoseGraph3>(a), std::get<PoseGraph3>(b));
}

// Rotation vector (axis * angle, radians) of a unit quaternion, angle in [0, pi].
Eigen::Vector3d Log(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::AngleAxisd aa(q);
  return aa.angle() * aa.axis();
}

struct Counts {
  std::size_t odometry = 0;
  std::size_t loops = 0;
};

template <class PoseT>
Counts CountEdges(const BasicPoseGraph<PoseT>& graph) {
  Counts counts;
  for (const auto& c : graph.constraints) {
    if (c.kind == ConstraintKind::kOdometry) {
      ++counts.odometry;
      EXPECT_EQ(c.to, c.from + 1);
    } else {
      EXPECT_EQ(c.kind, ConstraintKind::kLoop);
      EXPECT_LT(c.from + 1, c.to) << "a loop must not duplicate an odometry edge";
      ++counts.loops;
    }
  }
  return counts;
}

Counts CountEdges(const AnyPoseGraph& graph) {
  return std::visit([](const auto& g) { return CountEdges(g); }, graph);
}

const SyntheticKind kAllKinds[] = {SyntheticKind::kSphere, SyntheticKind::kGrid,
                                   SyntheticKind::kManhattan};

TEST(SyntheticGraphTest, SameSeedGivesBitwiseIdenticalGraphs) {
  for (SyntheticKind kind : kAllKinds) {
    SCOPED_TRACE(ToString(kind));
    SyntheticGraphOptions options = Options(kind, 1500, 42);
    options.loop_probability = 0.7;
    const SyntheticGraph a = GenerateSyntheticGraph(options);
    const SyntheticGraph b = GenerateSyntheticGraph(options);
    EXPECT_TRUE(SameBits(a.noisy, b.noisy));
    EXPECT_TRUE(SameBits(a.truth, b.truth));
  }
}

TEST(SyntheticGraphTest, DifferentSeedGivesDifferentGraphs) {
  for (SyntheticKind kind : kAllKinds) {
    SCOPED_TRACE(ToString(kind));
    const SyntheticGraph a = GenerateSyntheticGraph(Options(kind, 1500, 1));
    const SyntheticGraph b = GenerateSyntheticGraph(Options(kind, 1500, 2));
    EXPECT_FALSE(SameBits(a.noisy, b.noisy));
  }
}

TEST(SyntheticGraphTest, CountsAndIds) {
  for (SyntheticKind kind : kAllKinds) {
    for (std::size_t n : {2u, 3u, 10u, 1000u, 2500u}) {
      SCOPED_TRACE(std::string(ToString(kind)) + " N=" + std::to_string(n));
      const SyntheticGraph g = GenerateSyntheticGraph(Options(kind, n));
      EXPECT_EQ(Dimension(g.noisy), kind == SyntheticKind::kManhattan ? 2 : 3);
      EXPECT_EQ(Dimension(g.truth), Dimension(g.noisy));
      std::visit(
          [&](const auto& graph) {
            EXPECT_EQ(graph.NumVertices(), n);
            EXPECT_TRUE(graph.fixed.empty());
            VertexId expected = 0;
            for (const auto& [id, pose] : graph.vertices) EXPECT_EQ(id, expected++);
            for (const auto& c : graph.constraints) {
              EXPECT_TRUE(graph.HasVertex(c.from));
              EXPECT_TRUE(graph.HasVertex(c.to));
              EXPECT_EQ(c.robot, 0);
            }
          },
          g.noisy);
      const Counts counts = CountEdges(g.noisy);
      EXPECT_EQ(counts.odometry, n - 1);
      if (n >= 1000) {
        EXPECT_GT(counts.loops, 0u);
      }
    }
  }
}

TEST(SyntheticGraphTest, Sphere2500HasTheClassicEdgeCount) {
  const SyntheticGraph g = GenerateSyntheticGraph(Options(SyntheticKind::kSphere, 2500));
  const Counts counts = CountEdges(g.noisy);
  EXPECT_EQ(counts.odometry, 2499u);
  EXPECT_EQ(counts.loops, 2450u);  // N - R with R = 50 poses per turn, like sphere2500.g2o
}

TEST(SyntheticGraphTest, LoopProbabilityZeroAndOne) {
  for (SyntheticKind kind : kAllKinds) {
    SCOPED_TRACE(ToString(kind));
    SyntheticGraphOptions options = Options(kind, 2000);
    options.loop_probability = 0.0;
    const Counts none = CountEdges(GenerateSyntheticGraph(options).noisy);
    EXPECT_EQ(none.odometry, 1999u);
    EXPECT_EQ(none.loops, 0u);
    options.loop_probability = 1.0;
    const Counts all = CountEdges(GenerateSyntheticGraph(options).noisy);
    EXPECT_GT(all.loops, 0u);
    options.loop_probability = 0.5;
    const Counts half = CountEdges(GenerateSyntheticGraph(options).noisy);
    EXPECT_NEAR(static_cast<double>(half.loops), 0.5 * static_cast<double>(all.loops),
                0.1 * static_cast<double>(all.loops));
  }
}

template <class PoseT>
void ExpectTruthConsistent(const BasicPoseGraph<PoseT>& truth, const BasicPoseGraph<PoseT>& noisy) {
  ASSERT_EQ(truth.constraints.size(), noisy.constraints.size());
  for (std::size_t k = 0; k < truth.constraints.size(); ++k) {
    const auto& c = truth.constraints[k];
    const auto& n = noisy.constraints[k];
    EXPECT_EQ(c.from, n.from);
    EXPECT_EQ(c.to, n.to);
    EXPECT_EQ(c.kind, n.kind);
    EXPECT_TRUE(c.information == n.information);
    const PoseT expected = truth.vertices.at(c.from).inverse() * truth.vertices.at(c.to);
    const PoseT error = expected.inverse() * c.T_from_to;
    ASSERT_LT((c.T_from_to.translation - expected.translation).norm(), 1e-12) << "edge " << k;
    ASSERT_LT(error.angle(), 1e-12) << "edge " << k;
  }
  // Dead reckoning starts from the true pose 0.
  EXPECT_TRUE(SameBits(noisy.vertices.at(0), truth.vertices.at(0)));
}

TEST(SyntheticGraphTest, TruthMeasurementsMatchTruthVertices) {
  for (SyntheticKind kind : kAllKinds) {
    SCOPED_TRACE(ToString(kind));
    const SyntheticGraph g = GenerateSyntheticGraph(Options(kind, 3000));
    std::visit(
        [&](const auto& truth) {
          using Graph = std::decay_t<decltype(truth)>;
          ExpectTruthConsistent(truth, std::get<Graph>(g.noisy));
        },
        g.truth);
  }
}

TEST(SyntheticGraphTest, NoiseFreeNoisyGraphEqualsTruth) {
  for (SyntheticKind kind : kAllKinds) {
    SCOPED_TRACE(ToString(kind));
    SyntheticGraphOptions options = Options(kind, 2000);
    options.noise_translation = 0.0;
    options.noise_rotation = 0.0;
    const SyntheticGraph g = GenerateSyntheticGraph(options);
    std::visit(
        [&](const auto& truth) {
          using Graph = std::decay_t<decltype(truth)>;
          using Information = typename Graph::Constraint::Information;
          const Graph& noisy = std::get<Graph>(g.noisy);
          ASSERT_EQ(noisy.constraints.size(), truth.constraints.size());
          for (std::size_t k = 0; k < truth.constraints.size(); ++k) {
            const auto& c = noisy.constraints[k];
            EXPECT_TRUE(SameBits(c.T_from_to, truth.constraints[k].T_from_to)) << "edge " << k;
            EXPECT_TRUE(c.information == Information(Information::Identity() * 1e6));
          }
          // Vertices: dead reckoning of exact odometry, equal up to rounding.
          for (const auto& [id, pose] : truth.vertices) {
            const auto& dr = noisy.vertices.at(id);
            EXPECT_LT((dr.translation - pose.translation).norm(), 1e-8) << "vertex " << id;
            EXPECT_LT((pose.inverse() * dr).angle(), 1e-9) << "vertex " << id;
          }
        },
        g.truth);
  }
}

// Per-axis standard deviation of residual samples (rows: samples).
Eigen::VectorXd StdDev(const std::vector<Eigen::VectorXd>& samples, Eigen::VectorXd* mean) {
  const Eigen::Index dim = samples.front().size();
  Eigen::VectorXd m = Eigen::VectorXd::Zero(dim), var = Eigen::VectorXd::Zero(dim);
  for (const auto& s : samples) m += s;
  m /= static_cast<double>(samples.size());
  for (const auto& s : samples) var += (s - m).cwiseAbs2();
  var /= static_cast<double>(samples.size() - 1);
  *mean = m;
  return var.cwiseSqrt();
}

TEST(SyntheticGraphTest, EmpiricalNoiseMatchesRequestedSigma) {
  const double sigma_t = 0.1, sigma_r = 0.02;
  for (SyntheticKind kind : kAllKinds) {
    SCOPED_TRACE(ToString(kind));
    SyntheticGraphOptions options = Options(kind, 10000, 7);
    options.noise_translation = sigma_t;
    options.noise_rotation = sigma_r;
    const SyntheticGraph g = GenerateSyntheticGraph(options);
    std::vector<Eigen::VectorXd> t_res, r_res;
    if (const auto* truth3 = std::get_if<PoseGraph3>(&g.truth)) {
      const auto& noisy = std::get<PoseGraph3>(g.noisy);
      for (std::size_t k = 0; k < truth3->constraints.size(); ++k) {
        const Pose3& t = truth3->constraints[k].T_from_to;
        const Pose3& z = noisy.constraints[k].T_from_to;
        t_res.emplace_back(z.translation - t.translation);
        r_res.emplace_back(Log(t.rotation.conjugate() * z.rotation));
        const auto& info = noisy.constraints[k].information;
        ASSERT_NEAR(info(0, 0), 1.0 / (sigma_t * sigma_t), 1e-9);
        ASSERT_NEAR(info(5, 5), 1.0 / (sigma_r * sigma_r), 1e-6);
        ASSERT_EQ(info(0, 5), 0.0);
      }
    } else {
      const auto& truth2 = std::get<PoseGraph2>(g.truth);
      const auto& noisy = std::get<PoseGraph2>(g.noisy);
      for (std::size_t k = 0; k < truth2.constraints.size(); ++k) {
        const Pose2& t = truth2.constraints[k].T_from_to;
        const Pose2& z = noisy.constraints[k].T_from_to;
        t_res.emplace_back(z.translation - t.translation);
        r_res.emplace_back(Eigen::Matrix<double, 1, 1>(WrapAngle(z.theta - t.theta)));
        const auto& info = noisy.constraints[k].information;
        ASSERT_NEAR(info(1, 1), 1.0 / (sigma_t * sigma_t), 1e-9);
        ASSERT_NEAR(info(2, 2), 1.0 / (sigma_r * sigma_r), 1e-6);
      }
    }
    ASSERT_GT(t_res.size(), 10000u);
    Eigen::VectorXd t_mean, r_mean;
    const Eigen::VectorXd t_std = StdDev(t_res, &t_mean);
    const Eigen::VectorXd r_std = StdDev(r_res, &r_mean);
    for (Eigen::Index a = 0; a < t_std.size(); ++a) {
      EXPECT_NEAR(t_std[a], sigma_t, 0.03 * sigma_t) << "translation axis " << a;
      EXPECT_NEAR(t_mean[a], 0.0, 0.03 * sigma_t) << "translation axis " << a;
    }
    for (Eigen::Index a = 0; a < r_std.size(); ++a) {
      EXPECT_NEAR(r_std[a], sigma_r, 0.03 * sigma_r) << "rotation axis " << a;
      EXPECT_NEAR(r_mean[a], 0.0, 0.03 * sigma_r) << "rotation axis " << a;
    }
  }
}

TEST(SyntheticGraphTest, NoisyVerticesAreDeadReckoning) {
  const SyntheticGraph g = GenerateSyntheticGraph(Options(SyntheticKind::kSphere, 500));
  const auto& noisy = std::get<PoseGraph3>(g.noisy);
  Pose3 pose = noisy.vertices.at(0);
  for (const auto& c : noisy.constraints) {
    if (c.kind != ConstraintKind::kOdometry) continue;
    pose = pose * c.T_from_to;
    ASSERT_TRUE(SameBits(pose, noisy.vertices.at(c.to))) << "vertex " << c.to;
  }
  // With noise the dead reckoning drifts away from the truth.
  const auto& truth = std::get<PoseGraph3>(g.truth);
  EXPECT_GT((noisy.vertices.at(499).translation - truth.vertices.at(499).translation).norm(), 0.1);
}

TEST(SyntheticGraphTest, SphereGeometry) {
  const std::size_t n = 2500, ring = 50;
  const double radius = ring / (2.0 * kPi);
  const SyntheticGraph g = GenerateSyntheticGraph(Options(SyntheticKind::kSphere, n));
  const auto& truth = std::get<PoseGraph3>(g.truth);
  double max_step = 0.0;
  for (const auto& [id, pose] : truth.vertices) {
    EXPECT_NEAR(pose.translation.norm(), radius, 1e-9);
    // Body z is the outward normal, body x is tangent.
    const Eigen::Matrix3d r = pose.rotation_matrix();
    EXPECT_NEAR(r.col(2).dot(pose.translation.normalized()), 1.0, 1e-12);
    if (id > 0) {
      const Eigen::Vector3d step = pose.translation - truth.vertices.at(id - 1).translation;
      max_step = std::max(max_step, step.norm());
      EXPECT_GT(r.col(0).dot(step.normalized()), 0.99) << "vertex " << id;
    }
  }
  EXPECT_NEAR(max_step, 1.0, 0.01);  // 1 m at the equator
  for (const auto& c : truth.constraints) {
    if (c.kind != ConstraintKind::kLoop) continue;
    EXPECT_GE(c.to - c.from, static_cast<VertexId>(ring - 1));
    EXPECT_LE(c.to - c.from, static_cast<VertexId>(ring + 1));
    EXPECT_LT(c.T_from_to.translation.norm(), 1.0);
  }
}

TEST(SyntheticGraphTest, GridLoopsJoinLatticeNeighbours) {
  const SyntheticGraph g = GenerateSyntheticGraph(Options(SyntheticKind::kGrid, 1000));
  const auto& truth = std::get<PoseGraph3>(g.truth);
  const Counts counts = CountEdges(g.truth);
  EXPECT_EQ(counts.loops, 3u * 10u * 10u * 9u - 999u);  // all lattice edges of a full 10^3 cube
  for (const auto& c : truth.constraints) {
    const Eigen::Vector3d d =
        truth.vertices.at(c.to).translation - truth.vertices.at(c.from).translation;
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    EXPECT_NEAR(d.cwiseAbs().sum(), 1.0, 1e-12);
  }
}

TEST(SyntheticGraphTest, ManhattanIs2DAndLoopsLandOnRevisitedCells) {
  const SyntheticGraph g = GenerateSyntheticGraph(Options(SyntheticKind::kManhattan, 5000));
  ASSERT_TRUE(std::holds_alternative<PoseGraph2>(g.noisy));
  ASSERT_TRUE(std::holds_alternative<PoseGraph2>(g.truth));
  const auto& truth = std::get<PoseGraph2>(g.truth);
  for (const auto& [id, pose] : truth.vertices) {
    EXPECT_EQ(pose.translation.x(), std::round(pose.translation.x()));
    EXPECT_EQ(pose.translation.y(), std::round(pose.translation.y()));
    const double quarter = pose.theta / (kPi / 2.0);
    EXPECT_NEAR(quarter, std::round(quarter), 1e-12);
  }
  std::map<std::pair<VertexId, VertexId>, int> seen;
  std::map<VertexId, int> loops_per_pose;
  std::size_t loops = 0;
  for (const auto& c : truth.constraints) {
    const Eigen::Vector2d d =
        truth.vertices.at(c.to).translation - truth.vertices.at(c.from).translation;
    if (c.kind == ConstraintKind::kOdometry) {
      EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    } else {
      ++loops;
      EXPECT_LT(d.norm(), 1e-9) << c.from << " -> " << c.to;
      EXPECT_LE(++loops_per_pose[c.to], 3);
    }
    const int times = ++seen[std::make_pair(c.from, c.to)];
    EXPECT_EQ(times, 1) << "duplicate edge " << c.from << " -> " << c.to;
  }
  EXPECT_GT(loops, 1000u);
}

TEST(SyntheticGraphTest, InvalidOptionsThrowNamingTheField) {
  const auto expect_invalid = [](const SyntheticGraphOptions& options, const std::string& field) {
    std::string error;
    EXPECT_FALSE(options.IsValid(&error));
    EXPECT_NE(error.find(field), std::string::npos) << error;
    EXPECT_FALSE(options.IsValid(nullptr));
    try {
      GenerateSyntheticGraph(options);
      ADD_FAILURE() << "no exception for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  SyntheticGraphOptions options;
  EXPECT_TRUE(options.IsValid(nullptr));
  options.poses = 0;
  expect_invalid(options, "poses");
  options.poses = 1;
  expect_invalid(options, "poses");
  options.poses = SyntheticGraphOptions::kMaxPoses + 1;
  expect_invalid(options, "poses");
  options = {};
  options.noise_translation = -0.1;
  expect_invalid(options, "noise_translation");
  options.noise_translation = std::nan("");
  expect_invalid(options, "noise_translation");
  options = {};
  options.noise_rotation = std::numeric_limits<double>::infinity();
  expect_invalid(options, "noise_rotation");
  options = {};
  options.loop_probability = 1.5;
  expect_invalid(options, "loop_probability");
  options.loop_probability = std::nan("");
  expect_invalid(options, "loop_probability");
  options = {};
  options.kind = static_cast<SyntheticKind>(7);
  expect_invalid(options, "kind");
}

TEST(SyntheticGraphTest, RoundTripsThroughG2o) {
  const auto dir = test::TempDir("synthetic_g2o");
  for (SyntheticKind kind : kAllKinds) {
    SCOPED_TRACE(ToString(kind));
    const SyntheticGraph g = GenerateSyntheticGraph(Options(kind, 300));
    const std::string path = (dir / (std::string(ToString(kind)) + ".g2o")).string();
    WriteG2o(path, g.noisy);
    const G2oFile file = ReadG2o(path);
    EXPECT_TRUE(SameBits(file.graph, g.noisy));
  }
  std::filesystem::remove_all(dir);
}

TEST(SyntheticGraphTest, HundredThousandSpherePoses) {
  const SyntheticGraph g = GenerateSyntheticGraph(Options(SyntheticKind::kSphere, 100000));
  EXPECT_EQ(std::get<PoseGraph3>(g.noisy).NumVertices(), 100000u);
  EXPECT_EQ(std::get<PoseGraph3>(g.truth).NumVertices(), 100000u);
}

}  // namespace
}  // namespace cairn
