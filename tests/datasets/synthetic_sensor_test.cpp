// Synthetic sensor models: error statistics match the stated models; sequences are reproducible.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/sequence.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/frontend/camera_io.h"
#include "cairn/graph/error.h"

namespace cairn::synthetic {
namespace {

namespace fs = std::filesystem;

const Scene& DefaultScene() {
  static const Scene scene = GenerateRubbleScene(SceneOptions{});
  return scene;
}

// A large flat floor seen obliquely: depths from 0.6 m to 3 m.
Scene FloorScene() {
  Scene s;
  Primitive floor;
  floor.kind = PrimitiveKind::kBox;
  floor.role = "floor";
  floor.size = {40, 40, 0.1};
  floor.T_world_primitive = Pose3(Eigen::Quaterniond::Identity(), {0, 0, -0.05});
  floor.object_id = 1;
  floor.face_colors.assign(6, Eigen::Vector3d(0.6, 0.5, 0.4));
  floor.face_texture_seeds.assign(6, 5);
  s.primitives.push_back(floor);
  return s;
}

struct Moments {
  double n = 0, sum = 0, sum2 = 0;
  void Add(double v) {
    n += 1;
    sum += v;
    sum2 += v * v;
  }
  double Mean() const { return sum / n; }
  double Std() const { return std::sqrt(std::max(0.0, sum2 / n - Mean() * Mean())); }
};

TEST(SyntheticSensor, NoneIsExact) {
  PinholeCamera cam;
  TrajectoryOptions to;
  to.frames = 1;
  SensorConfig sensor;
  sensor.model = SensorModel::kNone;
  const SimulatedFrame s =
      SimulateFrame(DefaultScene(), cam, TraverseTrajectory(6, to)[0].T_world_body, 0.0, sensor, 1);
  ASSERT_EQ(s.frame.depth.type(), CV_32FC1);
  EXPECT_EQ(cv::norm(s.frame.depth, s.truth.depth, cv::NORM_INF), 0.0);
  ASSERT_TRUE(s.truth.T_world_camera.has_value());
  EXPECT_FALSE(s.truth.object_ids.empty());
}

TEST(SyntheticSensor, KinectNoiseGrowsWithZSquared) {
  const Scene scene = FloorScene();
  PinholeCamera cam;
  SensorConfig sensor;
  sensor.model = SensorModel::kKinect;
  const KinectModel& km = sensor.kinect;
  std::vector<Pose3> poses{LookPose({0, 0, 0.7}, 0, 70 * M_PI / 180),
                           LookPose({0, 0, 1.4}, 0, 50 * M_PI / 180),
                           LookPose({0, 0, 2.0}, 0, 50 * M_PI / 180),
                           LookPose({0, 0, 0.4}, 0, 12 * M_PI / 180)};  // grazing far floor
  const std::vector<std::pair<double, double>> bins{{0.6, 0.9}, {1.3, 1.6}, {1.9, 2.2}, {2.6, 3.0}};
  std::vector<Moments> m(bins.size());
  std::size_t missing_grazing = 0, grazing = 0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    for (int rep = 0; rep < 2; ++rep) {
      const SimulatedFrame s = SimulateFrame(scene, cam, poses[k], 0.0, sensor, 100 * k + rep);
      const Frame& f = s.frame;
      const RenderedView v = RenderView(scene, cam, poses[k]);
      for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
          const double z = s.truth.depth.at<float>(y, x), zm = f.depth.at<float>(y, x);
          const cv::Vec3f n = v.normal_camera.at<cv::Vec3f>(y, x);
          const Eigen::Vector3d ray =
              Eigen::Vector3d((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1).normalized();
          const double cos_inc = std::abs(n[0] * ray.x() + n[1] * ray.y() + n[2] * ray.z());
          if (z > 0 && cos_inc < std::cos(km.max_incidence_deg * M_PI / 180) - 1e-3) {
            ++grazing;
            missing_grazing += zm == 0;
          }
          if (!(zm > 0)) continue;
          for (std::size_t b = 0; b < bins.size(); ++b)
            if (z >= bins[b].first && z < bins[b].second) m[b].Add(zm - z);
        }
    }
  }
  EXPECT_GT(grazing, 1000u);
  EXPECT_EQ(missing_grazing, grazing);  // grazing pixels have no depth
  for (std::size_t b = 0; b < bins.size(); ++b) {
    const double zc = 0.5 * (bins[b].first + bins[b].second);
    // The expected std over the bin: sqrt(mean of (c z^2)^2) ~ c zc^2 (bins are narrow).
    const double expected = km.sigma_coefficient * zc * zc;
    std::printf(
        "kinect z in [%.1f, %.1f): n %.0f, mean %+.2f mm, std %.3f mm, model %.3f mm (ratio "
        "%.3f)\n",
        bins[b].first, bins[b].second, m[b].n, 1e3 * m[b].Mean(), 1e3 * m[b].Std(), 1e3 * expected,
        m[b].Std() / expected);
    ASSERT_GT(m[b].n, 5000);
    EXPECT_NEAR(m[b].Std() / expected, 1.0, 0.2);
    EXPECT_LT(std::abs(m[b].Mean()), 0.25 * expected);
  }
}

TEST(SyntheticSensor, KinectDropsDepthEdges) {
  PinholeCamera cam;
  TrajectoryOptions to;
  to.frames = 1;
  SensorConfig sensor;
  sensor.model = SensorModel::kKinect;
  const SimulatedFrame s =
      SimulateFrame(DefaultScene(), cam, TraverseTrajectory(6, to)[0].T_world_body, 0.0, sensor, 3);
  const Frame& f = s.frame;
  std::size_t edges = 0, kept = 0;
  for (int y = 1; y + 1 < cam.height; ++y)
    for (int x = 1; x + 1 < cam.width; ++x) {
      float lo = 1e9f, hi = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          lo = std::min(lo, s.truth.depth.at<float>(y + dy, x + dx));
          hi = std::max(hi, s.truth.depth.at<float>(y + dy, x + dx));
        }
      if (hi - lo > sensor.kinect.edge_threshold) {
        ++edges;
        kept += f.depth.at<float>(y, x) > 0;
      }
    }
  EXPECT_GT(edges, 1000u);
  EXPECT_EQ(kept, 0u);
  const double valid = cv::countNonZero(f.depth > 0) / static_cast<double>(cam.width * cam.height);
  std::printf("kinect valid fraction on the rubble: %.3f (%zu edge pixels)\n", valid, edges);
  EXPECT_GT(valid, 0.6);
}

TEST(SyntheticSensor, TofNoiseInverselyProportionalToAmplitude) {
  PinholeCamera cam;
  TrajectoryOptions to;
  to.frames = 4;
  SensorConfig sensor;
  sensor.model = SensorModel::kTof;
  const TofModel& tm = sensor.tof;
  const std::vector<double> edges{50, 100, 200, 400, 800, 1600};
  std::vector<Moments> raw(edges.size() - 1), normalised(edges.size() - 1), amp(edges.size() - 1);
  double worst_amplitude_error = 0;
  const Trajectory traj = TraverseTrajectory(6, to);
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const Frame f =
        SimulateFrame(DefaultScene(), cam, traj[i].T_world_body, 0.0, sensor, 40 + i).frame;
    const RenderedView v = RenderView(DefaultScene(), cam, traj[i].T_world_body);
    ASSERT_EQ(f.amplitude.type(), CV_32FC1);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const double z = v.depth.at<float>(y, x), r = v.range.at<float>(y, x),
                     a = f.amplitude.at<float>(y, x);
        if (!(z > 0)) continue;
        // A = k T rho cos(theta) / r^2.
        const cv::Vec3f al = v.albedo.at<cv::Vec3f>(y, x);
        const cv::Vec3f n = v.normal_camera.at<cv::Vec3f>(y, x);
        const Eigen::Vector3d ray =
            Eigen::Vector3d((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1).normalized();
        const double expected =
            tm.amplitude_scale * tm.integration_time_ms * (al[0] + al[1] + al[2]) / 3.0 *
            std::abs(n[0] * ray.x() + n[1] * ray.y() + n[2] * ray.z()) / (r * r);
        worst_amplitude_error =
            std::max(worst_amplitude_error,
                     std::abs(a - std::min(expected, tm.saturation)) / (1 + expected));
        const double zm = f.depth.at<float>(y, x);
        if (!(zm > 0)) continue;
        const double range_error = (zm / z - 1.0) * r;
        for (std::size_t b = 0; b + 1 < edges.size(); ++b)
          if (a >= edges[b] && a < edges[b + 1]) {
            raw[b].Add(range_error);
            normalised[b].Add(range_error / tm.RangeSigma(a));
            amp[b].Add(a);
          }
      }
  }
  EXPECT_LT(worst_amplitude_error, 1e-3);
  std::vector<double> log_a, log_s;
  for (std::size_t b = 0; b < raw.size(); ++b) {
    if (raw[b].n < 2000) continue;
    std::printf(
        "tof amplitude [%4.0f, %4.0f): n %6.0f, range error std %.2f mm, model at mean A %.2f mm, "
        "normalised std %.3f\n",
        edges[b], edges[b + 1], raw[b].n, 1e3 * raw[b].Std(), 1e3 * tm.RangeSigma(amp[b].Mean()),
        normalised[b].Std());
    EXPECT_NEAR(normalised[b].Std(), 1.0, 0.1);
    log_a.push_back(std::log(amp[b].Mean()));
    log_s.push_back(std::log(raw[b].Std()));
  }
  ASSERT_GE(log_a.size(), 3u);
  // Slope of log(std) against log(amplitude): -1 for noise inversely proportional to amplitude.
  double ma = 0, ms = 0;
  for (std::size_t i = 0; i < log_a.size(); ++i) {
    ma += log_a[i];
    ms += log_s[i];
  }
  ma /= log_a.size();
  ms /= log_s.size();
  double num = 0, den = 0;
  for (std::size_t i = 0; i < log_a.size(); ++i) {
    num += (log_a[i] - ma) * (log_s[i] - ms);
    den += (log_a[i] - ma) * (log_a[i] - ma);
  }
  std::printf("tof: slope of log std vs log amplitude %.3f (model -1)\n", num / den);
  EXPECT_NEAR(num / den, -1.0, 0.15);
}

TEST(SyntheticSensor, ColorNoiseIsSmallAndSeeded) {
  cv::Mat c(100, 100, CV_8UC3, cv::Scalar(100, 150, 200));
  const cv::Mat a = NoisyColor(c, 1.0, 5), b = NoisyColor(c, 1.0, 5), d = NoisyColor(c, 1.0, 6);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, d, cv::NORM_INF), 0.0);
  cv::Mat diff;
  cv::Mat(a).convertTo(diff, CV_64FC3);
  cv::Scalar mean, std;
  cv::meanStdDev(diff.reshape(1), mean, std);
  EXPECT_NEAR(std[0], std::sqrt(1.0 + 1.0 / 12 + 2500.0 * 2 / 3), 2.0);  // channel spread dominates
  EXPECT_LE(cv::norm(a, c, cv::NORM_INF), 6.0);
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every regular file of two folders, compared byte for byte.
void ExpectSameFolders(const fs::path& a, const fs::path& b) {
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    ASSERT_EQ(ReadAll(e.path()), ReadAll(b / rel)) << rel << " differs";
    ++files;
  }
  EXPECT_GT(files, 10u);
}

TEST(SyntheticSequence, SameSeedGivesIdenticalFilesAndSourceMatchesFiles) {
  for (SensorModel model : {SensorModel::kKinect, SensorModel::kTof}) {
    const fs::path base =
        fs::temp_directory_path() / (std::string("cairn_synth_seq_") + ToString(model));
    fs::remove_all(base);
    SequenceOptions o;
    o.camera = SyntheticCamera(160, 120, model);
    o.sensor.model = model;
    o.noise_seed = 9;
    TrajectoryOptions to;
    to.frames = 4;
    const Trajectory traj = LoopTrajectory(6, to);
    WriteSequence((base / "a").string(), DefaultScene(), traj, o);
    WriteSequence((base / "b").string(), GenerateRubbleScene(SceneOptions{}), traj, o);
    ExpectSameFolders(base / "a", base / "b");
    // The files hold what SyntheticSource renders.
    SyntheticSource source(DefaultScene(), traj, o);
    ASSERT_EQ(source.Size(), 4u);
    std::size_t i = 0;
    while (auto f = source.Next()) {
      ASSERT_NE(source.LastTruth(), nullptr);
      const FrameTruth& truth = *source.LastTruth();
      ASSERT_TRUE(truth.T_world_camera.has_value());
      EXPECT_EQ((truth.T_world_camera->translation - traj[i].T_world_body.translation).norm(), 0.0);
      const std::string stamp = StampName(traj[i].timestamp);
      const cv::Mat rgb =
          cv::imread((base / "a" / "rgb" / (stamp + ".png")).string(), cv::IMREAD_UNCHANGED);
      EXPECT_EQ(cv::norm(rgb, f->image, cv::NORM_INF), 0.0);
      const cv::Mat d16 =
          cv::imread((base / "a" / "depth" / (stamp + ".png")).string(), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(d16.type(), CV_16UC1);
      cv::Mat d;
      d16.convertTo(d, CV_32FC1, 1.0 / 5000);
      EXPECT_LE(cv::norm(d, f->depth, cv::NORM_INF), 0.5 / 5000 + 1e-6);
      const cv::Mat gt =
          cv::imread((base / "a" / "depth_gt" / (stamp + ".tiff")).string(), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(gt.type(), CV_32FC1);
      EXPECT_EQ(cv::norm(gt, truth.depth, cv::NORM_INF), 0.0);
      const cv::Mat ids =
          cv::imread((base / "a" / "ids" / (stamp + ".tiff")).string(), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(ids.type(), CV_32SC1);
      EXPECT_EQ(cv::norm(ids, truth.object_ids, cv::NORM_INF), 0.0);
      const cv::Mat faces =
          cv::imread((base / "a" / "faces" / (stamp + ".tiff")).string(), cv::IMREAD_UNCHANGED);
      EXPECT_EQ(cv::norm(faces, truth.face_ids, cv::NORM_INF), 0.0);
      if (model == SensorModel::kTof) {
        const cv::Mat amp = cv::imread((base / "a" / "amplitude" / (stamp + ".tiff")).string(),
                                       cv::IMREAD_UNCHANGED);
        EXPECT_EQ(cv::norm(amp, f->amplitude, cv::NORM_INF), 0.0);
      }
      ++i;
    }
    EXPECT_EQ(i, 4u);
    // Ground truth and camera read back.
    const Trajectory gt = ReadTumTrajectory((base / "a" / "groundtruth.txt").string());
    ASSERT_EQ(gt.size(), 4u);
    EXPECT_LT((gt[2].T_world_body.translation - traj[2].T_world_body.translation).norm(), 1e-12);
    SensorDescription desc;
    const PinholeCamera cam = ReadCameraJson((base / "a" / "camera.json").string(), &desc);
    EXPECT_EQ(cam.width, 160);
    EXPECT_EQ(desc.model, ToString(model));
    EXPECT_EQ(desc.depth_scale, 5000.0);
    // Different noise seed -> different files.
    o.noise_seed = 10;
    WriteSequence((base / "c").string(), DefaultScene(), traj, o);
    const std::string s0 = StampName(traj[0].timestamp);
    EXPECT_NE(ReadAll(base / "a" / "rgb" / (s0 + ".png")),
              ReadAll(base / "c" / "rgb" / (s0 + ".png")));
    EXPECT_EQ(ReadAll(base / "a" / "depth_gt" / (s0 + ".tiff")),
              ReadAll(base / "c" / "depth_gt" / (s0 + ".tiff")));
    fs::remove_all(base);
  }
}

TEST(SyntheticSequence, StructuredLightEndToEnd) {
  const fs::path base = fs::temp_directory_path() / "cairn_synth_seq_sl";
  fs::remove_all(base);
  SequenceOptions o;
  o.camera = SyntheticCamera(320, 240, SensorModel::kStructuredLight);
  o.sensor.model = SensorModel::kStructuredLight;
  TrajectoryOptions to;
  to.frames = 2;
  const Trajectory traj = TraverseTrajectory(6, to);
  WriteSequence((base / "a").string(), DefaultScene(), traj, o);
  const std::string s0 = StampName(traj[0].timestamp);
  const std::size_t images = 3 * o.sensor.rig.periods.size();
  for (std::size_t k = 0; k < images; ++k)
    EXPECT_TRUE(fs::exists(base / "a" / "fringe" / (s0 + "_" + std::to_string(k) + ".png"))) << k;
  const ProjectorCalibration rig = ReadProjectorCalibration((base / "a" / "camera.json").string());
  EXPECT_EQ(rig.camera.width, 320);
  const cv::Mat d16 =
      cv::imread((base / "a" / "depth" / (s0 + ".png")).string(), cv::IMREAD_UNCHANGED);
  const cv::Mat gt =
      cv::imread((base / "a" / "depth_gt" / (s0 + ".tiff")).string(), cv::IMREAD_UNCHANGED);
  const cv::Mat vis =
      cv::imread((base / "a" / "projector_visible" / (s0 + ".png")).string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(d16.empty());
  ASSERT_FALSE(vis.empty());
  std::vector<double> err;
  std::size_t both = 0, valid = 0;
  for (int y = 0; y < gt.rows; ++y)
    for (int x = 0; x < gt.cols; ++x) {
      if (vis.at<std::uint8_t>(y, x) == 0) continue;
      ++both;
      const double d = d16.at<std::uint16_t>(y, x) / 5000.0;
      if (d > 0) {
        ++valid;
        err.push_back(std::abs(d - gt.at<float>(y, x)));
      }
    }
  ASSERT_GT(both, 1000u);
  std::sort(err.begin(), err.end());
  std::printf(
      "structured light (320x240): valid %.3f of the pixels both see, median |error| %.3f mm\n",
      static_cast<double>(valid) / both, err.empty() ? NAN : 1e3 * err[err.size() / 2]);
  EXPECT_GT(static_cast<double>(valid) / both, 0.7);
  fs::remove_all(base);
}

TEST(SyntheticSequence, CliSameSeedTwiceAndBadScene) {
  const std::string binary = CAIRN_BINARY;
  if (!fs::exists(binary)) GTEST_SKIP() << "cairn not built";
  const fs::path base = fs::temp_directory_path() / "cairn_synth_cli";
  fs::remove_all(base);
  fs::create_directories(base);
  for (const char* d : {"a", "b"}) {
    const std::string cmd = binary + " synth --out " + (base / d).string() +
                            " --seed 4 --frames 3 --width 160 --height 120 --sensor kinect --quiet";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  ExpectSameFolders(base / "a", base / "b");
  {
    std::ofstream bad(base / "bad.json");
    bad << R"({"generator": {"debris": "lots"}})";
  }
  const std::string cmd = binary + " synth --out " + (base / "c").string() + " --scene " +
                          (base / "bad.json").string() + " --frames 1 2> " +
                          (base / "err.txt").string();
  EXPECT_NE(std::system(cmd.c_str()), 0);
  const std::string err = ReadAll(base / "err.txt");
  EXPECT_NE(err.find("generator.debris"), std::string::npos) << err;
  fs::remove_all(base);
}

}  // namespace
}  // namespace cairn::synthetic
