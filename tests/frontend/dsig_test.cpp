// dSig (seed 001): signatures are invariant to rigid motion; a rolled view is recognised and
// registered; bad input is a clear error.

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/frontend/dsig.h"
#include "cairn/frontend/rigid_ransac.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

TEST(Dsig, SignatureIsInvariantToRigidMotion) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  std::vector<Eigen::Vector3d> cloud(3000);
  for (auto& p : cloud) p = Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng));
  const Pose3 T = Pose3::FromRotationVector({0.4, -1.1, 0.7}, {2.0, -1.0, 0.5});
  std::vector<Eigen::Vector3d> moved;
  for (const auto& p : cloud) moved.push_back(T * p);
  const std::vector<float> a = DistanceSignature(cloud[0], cloud);
  const std::vector<float> b = DistanceSignature(moved[0], moved);
  ASSERT_EQ(a.size(), 64u);
  ASSERT_EQ(b.size(), 64u);
  EXPECT_LT(SignatureEmd(a.data(), b.data(), 64), 1e-4);
  for (std::size_t k = 1; k < a.size(); ++k)
    EXPECT_LE(a[k - 1], a[k]) << "bins are sorted distances";
  // A different point of the same cloud has a clearly different signature.
  const std::vector<float> other = DistanceSignature(cloud[1], cloud);
  EXPECT_GT(SignatureEmd(a.data(), other.data(), 64), 10 * SignatureEmd(a.data(), b.data(), 64));
  // Too few neighbours: no signature.
  EXPECT_TRUE(
      DistanceSignature(cloud[0], std::vector<Eigen::Vector3d>(cloud.begin(), cloud.begin() + 30))
          .empty());
}

Frame RubbleDepthFrame() {
  static const synthetic::Scene scene = synthetic::GenerateRubbleScene(synthetic::SceneOptions{});
  synthetic::TrajectoryOptions to;
  to.frames = 1;
  synthetic::SensorConfig sensor;
  sensor.model = synthetic::SensorModel::kNone;
  return synthetic::SimulateFrame(scene, PinholeCamera{},
                                  synthetic::TraverseTrajectory(6, to)[0].T_world_body, 0.0, sensor,
                                  1)
      .frame;
}

TEST(Dsig, ViewRolledBy180DegreesHasTheSameSignaturesAndIsRegistered) {
  const Frame frame = RubbleDepthFrame();
  // The same depth seen by a camera rolled 180 degrees about its optical axis.
  PinholeCamera rolled = frame.camera;
  rolled.cx = frame.camera.width - 1 - frame.camera.cx;
  rolled.cy = frame.camera.height - 1 - frame.camera.cy;
  cv::Mat depth_rolled;
  cv::rotate(frame.depth, depth_rolled, cv::ROTATE_180);
  DsigOptions options;
  options.grid_stride = 1;  // every downsampled pixel, so that each keypoint has its rolled twin
  const DsigFeatures a = ComputeDsig(frame.depth, cv::Mat(), frame.camera, options);
  const DsigFeatures b = ComputeDsig(depth_rolled, cv::Mat(), rolled, options);
  ASSERT_GT(a.points.size(), 1000u);
  ASSERT_EQ(a.points.size(), b.points.size());
  // Twin of a keypoint at pixel (u, v): (W-1-u, H-1-v).
  int compared = 0;
  for (std::size_t i = 0; i < a.points.size(); i += 37) {
    const Eigen::Vector2f twin(frame.camera.width - 1 - a.pixels[i].x(),
                               frame.camera.height - 1 - a.pixels[i].y());
    for (std::size_t j = 0; j < b.points.size(); ++j) {
      if ((b.pixels[j] - twin).norm() > 1e-3F) continue;
      EXPECT_LT(SignatureEmd(a.signatures.ptr<float>(static_cast<int>(i)),
                             b.signatures.ptr<float>(static_cast<int>(j)), 64),
                1e-4);
      ++compared;
    }
  }
  EXPECT_GT(compared, 20);

  const std::vector<KeypointMatch> matches = MatchDsig(b, a, options);
  ASSERT_GT(matches.size(), 100u);
  std::vector<Eigen::Vector3d> pa, pb;
  for (const KeypointMatch& m : matches) {
    pb.push_back(b.points[static_cast<std::size_t>(m.a)]);
    pa.push_back(a.points[static_cast<std::size_t>(m.b)]);
  }
  RigidRansacOptions ransac;
  ransac.inlier_threshold_m = 0.05;
  const RigidRansacResult r = EstimateRigidTransformRansac(pa, pb, ransac);
  ASSERT_TRUE(r.converged()) << r.message;
  // T_a_b = 180 degrees about the optical axis.
  const Pose3 truth = Pose3::FromRotationVector({0, 0, M_PI}, Eigen::Vector3d::Zero());
  EXPECT_LT((truth.inverse() * r.T_a_b).angle(), 1.0 * M_PI / 180);
  EXPECT_LT(r.T_a_b.translation.norm(), 0.01);

  // A prepared index of a, reused: the rolled twins again, and a's own keypoints (EMD 0).
  const DsigIndex index(a);
  EXPECT_EQ(index.size(), static_cast<int>(a.points.size()));
  EXPECT_EQ(index.bins(), 64);
  const std::vector<KeypointMatch> again = MatchDsig(b, index, options);
  EXPECT_GT(again.size(), 100u);
  const std::vector<KeypointMatch> self = MatchDsig(a, index, options);
  ASSERT_GT(self.size(), a.points.size() / 2);
  int identical = 0;
  for (const KeypointMatch& m : self) identical += (m.a == m.b && m.distance == 0.0F) ? 1 : 0;
  EXPECT_GT(identical, static_cast<int>(0.9 * static_cast<double>(self.size())));
}

TEST(Dsig, BadInputIsAClearError) {
  const PinholeCamera cam;
  EXPECT_THROW(ComputeDsig(cv::Mat(), cv::Mat(), cam), InputError);
  EXPECT_THROW(ComputeDsig(cv::Mat(480, 640, CV_16UC1), cv::Mat(), cam), InputError);
  EXPECT_THROW(
      ComputeDsig(cv::Mat(480, 640, CV_32FC1, cv::Scalar(1)), cv::Mat(240, 320, CV_8UC1), cam),
      InputError);
  // A depth-less image has no features, and that is not an error.
  EXPECT_TRUE(
      ComputeDsig(cv::Mat(480, 640, CV_32FC1, cv::Scalar(0)), cv::Mat(), cam).points.empty());
}

}  // namespace
}  // namespace cairn
