// Tests of Pose3, Pose2, WrapAngle, ConnectedComponents and InitializeFromSpanningTree.

#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cairn/graph/pose.h"
#include "cairn/graph/pose_graph.h"

namespace cairn {
namespace {

constexpr double kTol = 1e-12;

Pose3 MakePose3(double rx, double ry, double rz, double x, double y, double z) {
  return Pose3::FromRotationVector(Eigen::Vector3d(rx, ry, rz), Eigen::Vector3d(x, y, z));
}

Eigen::Matrix3d Pose2Matrix(const Pose2& p) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(p.theta).toRotationMatrix();
  m.topRightCorner<2, 1>() = p.translation;
  return m;
}

TEST(Pose3Test, ComposeMatchesMatrixProduct) {
  const Pose3 a = MakePose3(0.3, -0.2, 1.1, 1.0, 2.0, -3.0);
  const Pose3 b = MakePose3(-1.4, 0.5, 0.25, -0.5, 0.1, 4.0);
  EXPECT_TRUE((a * b).matrix().isApprox(a.matrix() * b.matrix(), kTol));
  const Eigen::Vector3d p(0.7, -1.3, 2.2);
  const Eigen::Vector4d p_h = a.matrix() * p.homogeneous();
  EXPECT_TRUE((a * p).isApprox(p_h.head<3>(), kTol));
}

TEST(Pose3Test, InverseMatchesMatrixInverse) {
  const Pose3 a = MakePose3(0.3, -0.2, 1.1, 1.0, 2.0, -3.0);
  EXPECT_TRUE(a.inverse().matrix().isApprox(a.matrix().inverse(), kTol));
  EXPECT_TRUE((a * a.inverse()).matrix().isApprox(Eigen::Matrix4d::Identity(), kTol));
  EXPECT_TRUE((a.inverse() * a).matrix().isApprox(Eigen::Matrix4d::Identity(), kTol));
}

TEST(Pose3Test, FromRotationVectorAndAngle) {
  const Eigen::Vector3d w(0.1, -0.4, 0.8);
  const Pose3 a = Pose3::FromRotationVector(w, Eigen::Vector3d::Zero());
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  EXPECT_TRUE(a.rotation_matrix().isApprox(expected, kTol));
  EXPECT_NEAR(a.angle(), w.norm(), kTol);
  EXPECT_EQ(Pose3::FromRotationVector(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 3)).angle(),
            0.0);
  // Angle stays in [0, pi] for a quaternion with negative w.
  Pose3 flipped = a;
  flipped.rotation.coeffs() *= -1.0;
  EXPECT_NEAR(flipped.angle(), w.norm(), kTol);
}

TEST(Pose2Test, ComposeAndInverseMatchMatrices) {
  const Pose2 a(1.0, -2.0, 2.5);
  const Pose2 b(0.5, 3.0, 1.5);  // a.theta + b.theta > pi: the result wraps
  const Pose2 ab = a * b;
  EXPECT_TRUE(Pose2Matrix(ab).isApprox(Pose2Matrix(a) * Pose2Matrix(b), kTol));
  EXPECT_GT(ab.theta, -M_PI);
  EXPECT_LE(ab.theta, M_PI);
  EXPECT_NEAR(ab.theta, 2.5 + 1.5 - 2.0 * M_PI, kTol);
  EXPECT_TRUE(Pose2Matrix(a.inverse()).isApprox(Pose2Matrix(a).inverse(), kTol));
  const Pose2 identity = a * a.inverse();
  EXPECT_NEAR(identity.translation.norm(), 0.0, kTol);
  EXPECT_NEAR(identity.theta, 0.0, kTol);
  const Eigen::Vector2d p(0.3, 0.9);
  EXPECT_TRUE((a * p).isApprox((Pose2Matrix(a) * p.homogeneous()).head<2>(), kTol));
}

TEST(Pose2Test, ToPose3IsRotationAboutZ) {
  const Pose2 a(1.0, -2.0, 0.7);
  const Eigen::Matrix4d m = a.ToPose3().matrix();
  Eigen::Matrix4d expected = Eigen::Matrix4d::Identity();
  expected.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).matrix();
  expected(0, 3) = 1.0;
  expected(1, 3) = -2.0;
  EXPECT_TRUE(m.isApprox(expected, kTol));
  EXPECT_NEAR(Pose2(0, 0, -0.7).angle(), 0.7, kTol);
}

TEST(WrapAngleTest, WrapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(-M_PI), M_PI);  // -pi maps to +pi: the interval is (-pi, pi]
  EXPECT_NEAR(WrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(2.0 * M_PI + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(WrapAngle(-2.0 * M_PI - 0.25), -0.25, 1e-12);
  EXPECT_NEAR(WrapAngle(7.0), 7.0 - 2.0 * M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-100.0), -100.0 + 32.0 * M_PI, 1e-12);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = WrapAngle(a);
    EXPECT_GT(w, -M_PI);
    EXPECT_LE(w, M_PI);
    EXPECT_NEAR(std::remainder(w - a, 2.0 * M_PI), 0.0, 1e-12);
  }
  // Already wrapped angles are returned exactly.
  EXPECT_EQ(WrapAngle(1.2345), 1.2345);
  EXPECT_EQ(WrapAngle(-3.1), -3.1);
}

template <class PoseT>
BasicConstraint<PoseT> Measure(const BasicPoseGraph<PoseT>& truth, VertexId from, VertexId to) {
  BasicConstraint<PoseT> c;
  c.from = from;
  c.to = to;
  c.T_from_to = truth.vertices.at(from).inverse() * truth.vertices.at(to);
  return c;
}

// Ground truth: a 3D graph with two components {1, 2, 3, 5} and {7, 8}, plus the isolated 10.
PoseGraph3 HandGraph3() {
  PoseGraph3 truth;
  truth.vertices[1] = MakePose3(0.1, 0.2, 0.3, 1.0, 0.0, 0.0);
  truth.vertices[2] = MakePose3(-0.5, 0.1, 1.0, 2.0, 1.0, 0.5);
  truth.vertices[3] = MakePose3(0.9, -0.3, 0.2, 0.0, -1.0, 2.0);
  truth.vertices[5] = MakePose3(0.0, 0.0, -2.5, 4.0, 4.0, 4.0);
  truth.vertices[7] = MakePose3(1.5, 0.0, 0.0, -3.0, 0.0, 1.0);
  truth.vertices[8] = MakePose3(0.0, 1.0, 0.0, -2.0, 1.0, 1.0);
  truth.vertices[10] = MakePose3(0.2, 0.2, 0.2, 9.0, 9.0, 9.0);
  truth.constraints.push_back(Measure(truth, 1, 2));
  truth.constraints.push_back(Measure(truth, 3, 2));  // reversed
  truth.constraints.push_back(Measure(truth, 5, 1));  // reversed
  truth.constraints.push_back(Measure(truth, 3, 5));  // closes a loop
  truth.constraints.push_back(Measure(truth, 8, 7));  // reversed
  return truth;
}

TEST(PoseGraphTest, ConnectedComponents) {
  const PoseGraph3 graph = HandGraph3();
  const std::vector<std::vector<VertexId>> expected = {{1, 2, 3, 5}, {7, 8}, {10}};
  EXPECT_EQ(ConnectedComponents(graph), expected);
}

TEST(PoseGraphTest, ConnectedComponentsIgnoresEdgesToMissingVertices) {
  PoseGraph2 graph;
  graph.vertices[0] = Pose2();
  graph.vertices[2] = Pose2();
  BasicConstraint<Pose2> c;
  c.from = 0;
  c.to = 1;  // no vertex 1
  graph.constraints.push_back(c);
  c.from = 1;
  c.to = 2;
  graph.constraints.push_back(c);
  const std::vector<std::vector<VertexId>> expected = {{0}, {2}};
  EXPECT_EQ(ConnectedComponents(graph), expected);
}

TEST(PoseGraphTest, InitializeFromSpanningTreeRecovers3dPoses) {
  const PoseGraph3 truth = HandGraph3();
  PoseGraph3 graph = truth;
  for (auto& [id, pose] : graph.vertices) {
    if (id != 1 && id != 7) pose = Pose3::Identity();
  }
  graph.vertices[7] = truth.vertices.at(7);
  // Keep 1; the component {7, 8} has no kept vertex, so it grows from 7, which keeps its pose.
  const std::size_t set = InitializeFromSpanningTree(graph, {1});
  EXPECT_EQ(set, 4u);  // 2, 3, 5 and 8 (10 is isolated and keeps its pose)
  for (const auto& [id, pose] : truth.vertices) {
    if (id == 10) continue;
    SCOPED_TRACE(id);
    EXPECT_TRUE(graph.vertices.at(id).matrix().isApprox(pose.matrix(), 1e-12));
  }
  EXPECT_TRUE(graph.vertices.at(10).matrix().isApprox(Eigen::Matrix4d::Identity(), 0.0));
}

TEST(PoseGraphTest, InitializeFromSpanningTreeRecovers2dPoses) {
  PoseGraph2 truth;
  truth.vertices[0] = Pose2(0.0, 0.0, 0.0);
  truth.vertices[1] = Pose2(1.0, 0.5, 2.0);
  truth.vertices[2] = Pose2(-1.0, 3.0, -2.9);
  truth.vertices[3] = Pose2(4.0, -2.0, 3.1);
  truth.constraints.push_back(Measure(truth, 1, 0));  // reversed
  truth.constraints.push_back(Measure(truth, 1, 2));
  truth.constraints.push_back(Measure(truth, 3, 2));  // reversed
  PoseGraph2 graph = truth;
  for (auto& [id, pose] : graph.vertices) pose = Pose2();
  EXPECT_EQ(InitializeFromSpanningTree(graph, {0}), 3u);
  for (const auto& [id, pose] : truth.vertices) {
    SCOPED_TRACE(id);
    EXPECT_NEAR((graph.vertices.at(id).translation - pose.translation).norm(), 0.0, 1e-12);
    EXPECT_NEAR(WrapAngle(graph.vertices.at(id).theta - pose.theta), 0.0, 1e-12);
  }
}

TEST(PoseGraphTest, InitializeFromSpanningTreeKeepsSeveralVertices) {
  PoseGraph2 truth;
  truth.vertices[0] = Pose2(0.0, 0.0, 0.0);
  truth.vertices[1] = Pose2(1.0, 0.0, 0.5);
  truth.vertices[2] = Pose2(2.0, 1.0, 1.0);
  truth.constraints.push_back(Measure(truth, 0, 1));
  truth.constraints.push_back(Measure(truth, 1, 2));
  PoseGraph2 graph = truth;
  graph.vertices[1] = Pose2();
  EXPECT_EQ(InitializeFromSpanningTree(graph, {0, 2}), 1u);
  EXPECT_NEAR((graph.vertices.at(1).translation - truth.vertices.at(1).translation).norm(), 0.0,
              1e-12);
  EXPECT_EQ(graph.vertices.at(2).theta, 1.0);  // kept vertices are untouched
}

}  // namespace
}  // namespace cairn
