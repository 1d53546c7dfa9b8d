// Chordal initialisation against a dense reference solve of the same two linear least-squares
// problems (initialization.h), on noisy graphs with non-contiguous ids, anchors in the middle,
// parallel edges and two connected components; and SE-Sync's precisions against explicit inverses.

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "backend/src/sqrt_information.h"
#include "cairn/backend/initialization.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

double Kappa(const Constraint3& c) {
  return internal::RotationPrecision3(c.information.block<3, 3>(3, 3));
}
double Kappa(const Constraint2& c) {
  return c.information(2, 2) > 0.0 ? c.information(2, 2) : 1e-12;
}
template <class C>
double Tau(const C& c) {
  constexpr int D = C::Pose::kDimension;
  return internal::TranslationPrecision<D>(c.information.template block<D, D>(0, 0));
}

void SetRotation(Pose3& pose, const Eigen::Matrix3d& R) {
  pose.rotation = Eigen::Quaterniond(R).normalized();
}
void SetRotation(Pose2& pose, const Eigen::Matrix2d& R) {
  pose.theta = std::atan2(R(1, 0), R(0, 0));
}

// The relaxation solved densely: rotations minimise sum kappa ||R_j - R_i R~||_F^2 over all D x D
// matrices (anchors fixed), projected to SO(D); then translations minimise
// sum tau ||t_j - t_i - R_i t~||^2.
template <class PoseT>
void DenseChordal(BasicPoseGraph<PoseT>& graph, const std::set<VertexId>& anchors) {
  constexpr int D = PoseT::kDimension;
  using MatrixD = Eigen::Matrix<double, D, D>;
  std::map<VertexId, int> index;
  int m = 0;
  for (const auto& [id, pose] : graph.vertices) index[id] = anchors.count(id) ? -1 : m++;
  // Rotations: unknown vector x = [vec(R_v^T)] per vertex (D*D entries); residual per edge
  // sqrt(k) (R_j - R_i R~) is linear in the entries of R_i, R_j.
  const int n = D * D * m;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  auto entry = [&](int v, int r, int c) { return D * D * v + D * r + c; };  // R_v(r, c)
  for (const auto& c : graph.constraints) {
    const double k = Kappa(c);
    const MatrixD Rm = c.T_from_to.rotation_matrix();
    const int i = index.at(c.from), j = index.at(c.to);
    const MatrixD Ri = graph.vertices.at(c.from).rotation_matrix();
    const MatrixD Rj = graph.vertices.at(c.to).rotation_matrix();
    // Residual entry (r, s): R_j(r, s) - sum_q R_i(r, q) Rm(q, s).
    for (int r = 0; r < D; ++r)
      for (int s = 0; s < D; ++s) {
        Eigen::VectorXd row = Eigen::VectorXd::Zero(n);
        double constant = 0.0;
        if (j >= 0)
          row[entry(j, r, s)] += 1.0;
        else
          constant += Rj(r, s);
        for (int q = 0; q < D; ++q) {
          if (i >= 0)
            row[entry(i, r, q)] -= Rm(q, s);
          else
            constant -= Ri(r, q) * Rm(q, s);
        }
        A += k * row * row.transpose();
        g -= k * constant * row;
      }
  }
  const Eigen::VectorXd x = A.llt().solve(g);
  for (auto& [id, pose] : graph.vertices) {
    const int v = index.at(id);
    if (v < 0) continue;
    MatrixD M;
    for (int r = 0; r < D; ++r)
      for (int s = 0; s < D; ++s) M(r, s) = x[entry(v, r, s)];
    Eigen::JacobiSVD<MatrixD> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    MatrixD S = MatrixD::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) S(D - 1, D - 1) = -1.0;
    SetRotation(pose, svd.matrixU() * S * svd.matrixV().transpose());
  }
  // Translations.
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(m, m), b = Eigen::MatrixXd::Zero(m, D);
  for (const auto& c : graph.constraints) {
    const double w = Tau(c);
    const int i = index.at(c.from), j = index.at(c.to);
    const Eigen::Matrix<double, D, 1> d =
        graph.vertices.at(c.from).rotation_matrix() * c.T_from_to.translation;
    // residual t_j - t_i - d
    Eigen::VectorXd row = Eigen::VectorXd::Zero(m);
    Eigen::Matrix<double, 1, D> constant = -d.transpose();
    if (j >= 0)
      row[j] += 1.0;
    else
      constant += graph.vertices.at(c.to).translation.transpose();
    if (i >= 0)
      row[i] -= 1.0;
    else
      constant -= graph.vertices.at(c.from).translation.transpose();
    L += w * row * row.transpose();
    b -= w * row * constant;
  }
  const Eigen::MatrixXd T = L.llt().solve(b);
  for (auto& [id, pose] : graph.vertices)
    if (index.at(id) >= 0) pose.translation = T.row(index.at(id)).transpose();
}

Pose3 RandomPose(std::mt19937& rng, double scale, Pose3*) {
  std::normal_distribution<double> n(0.0, scale);
  return Pose3::FromRotationVector(Eigen::Vector3d(n(rng), n(rng), n(rng)),
                                   Eigen::Vector3d(n(rng), n(rng), n(rng)));
}
Pose2 RandomPose(std::mt19937& rng, double scale, Pose2*) {
  std::normal_distribution<double> n(0.0, scale);
  return Pose2(n(rng), n(rng), n(rng));
}

// Two chains of 12 vertices (ids 10, 13, 16, ...; the second from 1000) with random loop edges,
// two parallel edges and random positive definite information.
template <class PoseT>
BasicPoseGraph<PoseT> RandomGraph(std::mt19937& rng) {
  constexpr int T = PoseT::kTangentDim;
  BasicPoseGraph<PoseT> g;
  std::normal_distribution<double> n(0.0, 1.0);
  auto information = [&] {
    Eigen::Matrix<double, T, T> A;
    for (int k = 0; k < T * T; ++k) A.data()[k] = n(rng);
    return Eigen::Matrix<double, T, T>(A * A.transpose() + Eigen::Matrix<double, T, T>::Identity());
  };
  for (VertexId base : {VertexId(10), VertexId(1000)}) {
    std::vector<VertexId> ids;
    for (int k = 0; k < 12; ++k) ids.push_back(base + 3 * k);
    for (VertexId id : ids) g.vertices[id] = RandomPose(rng, 1.0, static_cast<PoseT*>(nullptr));
    auto add = [&](VertexId a, VertexId b) {
      BasicConstraint<PoseT> c;
      c.from = a;
      c.to = b;
      c.T_from_to = RandomPose(rng, 0.5, static_cast<PoseT*>(nullptr));
      c.information = information();
      g.constraints.push_back(c);
    };
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) add(ids[k], ids[k + 1]);
    add(ids[7], ids[2]);
    add(ids[0], ids[11]);
    add(ids[3], ids[9]);
    add(ids[3], ids[9]);  // parallel
    add(ids[9], ids[3]);  // and reversed
  }
  return g;
}

template <class PoseT>
void ExpectMatchesDenseReference(std::uint32_t seed) {
  std::mt19937 rng(seed);
  BasicPoseGraph<PoseT> graph = RandomGraph<PoseT>(rng);
  // Anchors inside the chains; the second component has two.
  const std::set<VertexId> anchors = {19, 1006, 1021};
  BasicPoseGraph<PoseT> reference = graph;
  InitializeChordal(graph, anchors);
  DenseChordal(reference, anchors);
  for (const auto& [id, pose] : reference.vertices) {
    const PoseT& got = graph.vertices.at(id);
    EXPECT_LT((got.translation - pose.translation).norm(), 1e-9) << "vertex " << id;
    EXPECT_LT((got.rotation_matrix() - pose.rotation_matrix()).norm(), 1e-9) << "vertex " << id;
  }
}

TEST(ChordalInitializationTest, MatchesDenseReference3D) {
  for (std::uint32_t seed : {1u, 2u, 3u}) ExpectMatchesDenseReference<Pose3>(seed);
}

TEST(ChordalInitializationTest, MatchesDenseReference2D) {
  for (std::uint32_t seed : {4u, 5u, 6u}) ExpectMatchesDenseReference<Pose2>(seed);
}

TEST(ChordalInitializationTest, ComponentWithoutAnchorIsSingular) {
  std::mt19937 rng(8);
  PoseGraph3 graph = RandomGraph<Pose3>(rng);
  EXPECT_THROW(InitializeChordal(graph, {19}), InputError);
  Constraint3 c;
  c.from = 10;
  c.to = 7;  // missing vertex
  graph.constraints.push_back(c);
  EXPECT_THROW(InitializeChordal(graph, {19, 1000}), InputError);
}

// tau = D / tr(Omega^-1), kappa = 3 / (2 tr(Omega_RR^-1)), the mean diagonal when not positive
// definite.
TEST(SePrecisionTest, MatchesExplicitInverse) {
  std::mt19937 rng(12);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3d A3;
    Eigen::Matrix2d A2;
    for (int k = 0; k < 9; ++k) A3.data()[k] = n(rng);
    for (int k = 0; k < 4; ++k) A2.data()[k] = n(rng);
    const Eigen::Matrix3d S3 = A3 * A3.transpose() + 0.1 * Eigen::Matrix3d::Identity();
    const Eigen::Matrix2d S2 = A2 * A2.transpose() + 0.1 * Eigen::Matrix2d::Identity();
    EXPECT_NEAR(internal::TranslationPrecision<3>(S3), 3.0 / S3.inverse().trace(),
                1e-12 * S3.norm());
    EXPECT_NEAR(internal::TranslationPrecision<2>(S2), 2.0 / S2.inverse().trace(),
                1e-12 * S2.norm());
    EXPECT_NEAR(internal::RotationPrecision3(S3), 1.5 / S3.inverse().trace(), 1e-12 * S3.norm());
  }
  Eigen::Matrix3d singular = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  singular(2, 2) = 0.0;
  EXPECT_DOUBLE_EQ(internal::TranslationPrecision<3>(singular), 1.0);
  EXPECT_DOUBLE_EQ(internal::RotationPrecision3(singular), 0.5);
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;
  EXPECT_DOUBLE_EQ(internal::TranslationPrecision<2>(indefinite), 1.0);
}

// Positive definite information: U is the Cholesky factor; positive semi-definite: the eigen path,
// not counted as repaired.
TEST(SqrtInformationTest, SemiDefiniteIsNotRepaired) {
  Eigen::Matrix3d psd;
  psd << 2.0, 2.0, 0.0, 2.0, 2.0, 0.0, 0.0, 0.0, 3.0;
  const auto s = internal::ComputeSqrtInformation<3>(psd);
  EXPECT_FALSE(s.repaired);
  EXPECT_LT((s.U.transpose() * s.U - psd).norm(), 1e-12);
  Eigen::Matrix3d pd;
  pd << 4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0;
  const auto t = internal::ComputeSqrtInformation<3>(pd);
  EXPECT_FALSE(t.repaired);
  EXPECT_LT((t.U.transpose() * t.U - pd).norm(), 1e-12);
  EXPECT_EQ(t.U(1, 0), 0.0);  // upper triangular
}

}  // namespace
}  // namespace cairn
