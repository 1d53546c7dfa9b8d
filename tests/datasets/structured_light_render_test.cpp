// Structured light end to end on the synthetic rubble scene: fringe simulation (8-bit, 1 grey level
// of noise) -> decoding -> depth against the noise-free render, and the visibility masks.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "cairn/datasets/synthetic/renderer.h"
#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/structured_light.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/frontend/structured_light.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

using synthetic::ProjectorVisibility;
using synthetic::SimulatedFrame;
using synthetic::SimulateStructuredLight;
using synthetic::StructuredLightNoise;

struct Accuracy {
  double rms_mm = 0, p95_mm = 0, max_mm = 0, valid_fraction = 0, depth_min = 1e9, depth_max = 0;
  std::size_t valid = 0, visible = 0, valid_outside = 0;
};

Accuracy Measure(const std::vector<SimulatedFrame>& frames, const std::vector<cv::Mat>& visible) {
  Accuracy a;
  std::vector<double> errors;
  std::size_t valid_visible = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const Frame& fr = frames[f].frame;
    const cv::Mat& depth_truth = frames[f].truth.depth;
    for (int v = 0; v < fr.depth.rows; ++v)
      for (int u = 0; u < fr.depth.cols; ++u) {
        const bool vis = visible[f].at<unsigned char>(v, u) != 0;
        const float gt = depth_truth.at<float>(v, u);
        if (vis) {
          ++a.visible;
          a.depth_min = std::min<double>(a.depth_min, gt);
          a.depth_max = std::max<double>(a.depth_max, gt);
        }
        if (!fr.valid.at<unsigned char>(v, u)) continue;
        if (vis)
          ++valid_visible;
        else
          ++a.valid_outside;
        errors.push_back(std::abs(double(fr.depth.at<float>(v, u)) - gt) * 1e3);
      }
  }
  a.valid = errors.size();
  double sq = 0;
  for (double e : errors) sq += e * e;
  a.rms_mm = std::sqrt(sq / std::max<std::size_t>(1, errors.size()));
  std::sort(errors.begin(), errors.end());
  if (!errors.empty()) {
    a.p95_mm = errors[static_cast<std::size_t>(0.95 * (errors.size() - 1))];
    a.max_mm = errors.back();
  }
  a.valid_fraction = a.visible ? double(valid_visible) / a.visible : 0;
  return a;
}

class StructuredLightRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    synthetic::SceneOptions so;
    so.seed = 1;  // the scene `cairn synth` makes by default
    scene_ = synthetic::GenerateRubbleScene(so);
    synthetic::TrajectoryOptions to;
    to.frames = 300;
    const Trajectory traverse = synthetic::TraverseTrajectory(so.room_size, to);
    for (std::size_t i : {0u, 100u, 200u, 299u}) poses_.push_back(traverse[i].T_world_body);
    const synthetic::Scene& scene = scene_;
    (void)scene;
  }
  static synthetic::Scene scene_;
  static std::vector<Pose3> poses_;
};
synthetic::Scene StructuredLightRender::scene_;
std::vector<Pose3> StructuredLightRender::poses_;

TEST_F(StructuredLightRender, DefaultRigMeetsTheAccuracyTargetOnRubble) {
  const ProjectorCalibration cal = DefaultStructuredLightRig();
  std::vector<SimulatedFrame> frames;
  std::vector<cv::Mat> visible;
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    cv::Mat vis;
    frames.push_back(
        SimulateStructuredLight(scene_, cal, poses_[i], StructuredLightNoise{}, 17 + i, &vis));
    visible.push_back(vis);
    ASSERT_EQ(frames.back().frame.fringe.size(), 15u);
    ASSERT_EQ(frames.back().frame.fringe[0].type(), CV_8UC1);
    ASSERT_EQ(frames.back().frame.image.type(), CV_8UC3);
  }
  const Accuracy a = Measure(frames, visible);
  std::printf(
      "rubble, default rig, 8-bit, 1 grey level: rms %.3f mm, p95 %.3f mm, max %.2f mm, valid %.2f "
      "%% "
      "of %zu both-visible pixels (%zu valid outside), truth depth %.2f-%.2f m\n",
      a.rms_mm, a.p95_mm, a.max_mm, 100 * a.valid_fraction, a.visible, a.valid_outside, a.depth_min,
      a.depth_max);
  EXPECT_LE(a.rms_mm, 1.0);
  EXPECT_GE(a.valid_fraction, 0.95);
  EXPECT_EQ(a.valid_outside, 0u);  // nothing decoded where the projector does not reach
  EXPECT_GT(a.visible, 0.6 * 640 * 480 * poses_.size());
  EXPECT_GE(a.depth_min, 0.6);
  EXPECT_LE(a.depth_max, 1.5);
}

TEST_F(StructuredLightRender, DepthOnlyVisibilityAgreesWithTheShadowMap) {
  const ProjectorCalibration cal = DefaultStructuredLightRig();
  for (const Pose3& T : {poses_[0], poses_[2]}) {
    const cv::Mat exact = ProjectorVisibility(scene_, cal, T);
    const auto view = synthetic::RenderView(scene_, cal.camera, T);
    const cv::Mat approx = ProjectorVisibilityFromDepth(view.depth, cal);
    cv::Mat differ;
    cv::bitwise_xor(exact, approx, differ);
    const double frac = cv::countNonZero(differ) / double(cv::countNonZero(exact));
    std::printf("visibility from depth vs shadow map: %.3f %% of the pixels differ\n", 100 * frac);
    EXPECT_LT(frac, 0.01);
  }
}

TEST_F(StructuredLightRender, DeterministicInTheSeedAndNoiseFreeIsExact) {
  const ProjectorCalibration cal = DefaultStructuredLightRig();
  const Frame a = SimulateStructuredLight(scene_, cal, poses_[1], StructuredLightNoise{}, 5).frame;
  const Frame b = SimulateStructuredLight(scene_, cal, poses_[1], StructuredLightNoise{}, 5).frame;
  const Frame c = SimulateStructuredLight(scene_, cal, poses_[1], StructuredLightNoise{}, 6).frame;
  for (std::size_t i = 0; i < a.fringe.size(); ++i)
    EXPECT_EQ(cv::norm(a.fringe[i], b.fringe[i], cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.fringe[0], c.fringe[0], cv::NORM_L1), 0.0);
  // No noise, no quantisation: the decoded depth equals the rendered depth.
  StructuredLightNoise exact;
  exact.grey_noise_std = 0.0;
  exact.quantize_8bit = false;
  cv::Mat vis;
  const SimulatedFrame e = SimulateStructuredLight(scene_, cal, poses_[1], exact, 1, &vis);
  const Accuracy acc = Measure({e}, {vis});
  std::printf("noise-free float fringes on rubble: rms %.2e mm, max %.2e mm, valid %.2f %%\n",
              acc.rms_mm, acc.max_mm, 100 * acc.valid_fraction);
  EXPECT_LT(acc.max_mm, 1e-3);
  EXPECT_GT(acc.valid_fraction, 0.97);
}

TEST_F(StructuredLightRender, RejectsADistortedCameraAndBadNoise) {
  ProjectorCalibration cal = DefaultStructuredLightRig();
  cal.camera.distortion[0] = 0.1;
  EXPECT_THROW(SimulateStructuredLight(scene_, cal, poses_[0], {}, 1), InputError);
  StructuredLightNoise bad;
  bad.grey_noise_std = -1;
  EXPECT_THROW(SimulateStructuredLight(scene_, DefaultStructuredLightRig(), poses_[0], bad, 1),
               InputError);
}

TEST_F(StructuredLightRender, DecodeSpeed) {
  const ProjectorCalibration cal = DefaultStructuredLightRig();
  const Frame f = SimulateStructuredLight(scene_, cal, poses_[0], {}, 1).frame;
  const FringeDecoder decoder(cal);
  const int n = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) decoder.Decode(f.fringe);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("decode 640x480, 5 periods (15 images): %.1f frames/s (single core)\n", n / s);
}

}  // namespace
}  // namespace cairn
