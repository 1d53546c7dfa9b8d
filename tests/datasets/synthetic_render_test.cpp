// Synthetic scenes: generation, JSON, rasteriser exactness, determinism, speed, trajectories.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "cairn/datasets/synthetic/renderer.h"
#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/sequence.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/graph/error.h"

namespace cairn::synthetic {
namespace {

namespace fs = std::filesystem;

bool SameMat(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

const Scene& DefaultScene() {
  static const Scene scene = GenerateRubbleScene(SceneOptions{});
  return scene;
}

TEST(SyntheticScene, SameSeedSameSceneDifferentSeedDifferent) {
  SceneOptions o;
  o.seed = 7;
  const Scene a = GenerateRubbleScene(o), b = GenerateRubbleScene(o);
  ASSERT_EQ(a.primitives.size(), b.primitives.size());
  Scene ea = a, eb = b;
  ea.generator.reset();
  eb.generator.reset();
  EXPECT_EQ(SceneJsonText(ea), SceneJsonText(eb));
  o.seed = 8;
  Scene c = GenerateRubbleScene(o);
  c.generator.reset();
  EXPECT_NE(SceneJsonText(ea), SceneJsonText(c));
  // Every role is present and ids are unique.
  for (const char* role : {"floor", "wall", "slab", "box", "cylinder", "debris"}) {
    EXPECT_TRUE(std::any_of(a.primitives.begin(), a.primitives.end(), [&](const Primitive& p) {
      return p.role == role;
    })) << role;
  }
  std::vector<int> ids;
  for (const auto& p : a.primitives) ids.push_back(p.object_id);
  std::sort(ids.begin(), ids.end());
  EXPECT_TRUE(std::adjacent_find(ids.begin(), ids.end()) == ids.end());
}

TEST(SyntheticScene, CorridorIsFree) {
  for (std::uint64_t seed : {1u, 2u, 3u, 99u}) {
    SceneOptions o;
    o.seed = seed;
    const Scene s = GenerateRubbleScene(o);
    const double h = o.room_size / 2;
    for (const auto& p : s.primitives) {
      if (p.role == "floor" || p.role == "wall") continue;
      for (int i = -1; i <= 1; i += 2)
        for (int j = -1; j <= 1; j += 2)
          for (int k = -1; k <= 1; k += 2) {
            const Eigen::Vector3d q =
                p.T_world_primitive *
                Eigen::Vector3d(i * p.size.x() / 2, j * p.size.y() / 2, k * p.size.z() / 2);
            const double offset = h - std::max(std::abs(q.x()), std::abs(q.y()));
            EXPECT_FALSE(offset > 1.0 + 1e-9 && offset < 1.6 - 1e-9)
                << "seed " << seed << " object " << p.object_id << " (" << p.role
                << ") reaches into the corridor";
            if (offset <= 1.0) {
              EXPECT_LT(q.z(), 0.4501) << "band object too tall: " << p.object_id;
            }
          }
    }
  }
}

TEST(SyntheticScene, JsonRoundTripRendersIdentically) {
  const Scene& scene = DefaultScene();
  const fs::path dir = fs::temp_directory_path() / "cairn_synth_json";
  fs::create_directories(dir);
  // Compact generator form.
  WriteSceneJson((dir / "gen.json").string(), scene);
  const Scene g = ReadSceneJson((dir / "gen.json").string());
  // Explicit primitives.
  Scene explicit_scene = scene;
  explicit_scene.generator.reset();
  WriteSceneJson((dir / "explicit.json").string(), explicit_scene);
  const Scene e = ReadSceneJson((dir / "explicit.json").string());
  ASSERT_EQ(g.primitives.size(), scene.primitives.size());
  ASSERT_EQ(e.primitives.size(), scene.primitives.size());
  PinholeCamera cam;
  cam.width = 160;
  cam.height = 120;
  cam.fx = cam.fy = 131.25;
  cam.cx = 79.5;
  cam.cy = 59.5;
  TrajectoryOptions to;
  to.frames = 1;
  const Pose3 T = TraverseTrajectory(6.0, to).front().T_world_body;
  const RenderedView a = RenderView(scene, cam, T), b = RenderView(g, cam, T),
                     c = RenderView(e, cam, T);
  EXPECT_TRUE(SameMat(a.color, b.color));
  EXPECT_TRUE(SameMat(a.color, c.color));
  EXPECT_TRUE(SameMat(a.depth, c.depth));
  EXPECT_TRUE(SameMat(a.face_ids, c.face_ids));
}

TEST(SyntheticScene, BadJsonNamesTheField) {
  const auto message = [](const std::string& text) {
    try {
      ParseSceneJson(text, "bad.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{").find("bad.json: not valid JSON"), std::string::npos);
  EXPECT_NE(message("[]").find("bad.json"), std::string::npos);
  EXPECT_NE(message("{}").find("\"generator\" or \"primitives\""), std::string::npos);
  EXPECT_NE(message(R"({"generator": {"boxes": -1}})").find("generator.boxes"), std::string::npos);
  EXPECT_NE(message(R"({"generator": {"boxs": 3}})").find("generator.boxs: unknown key"),
            std::string::npos);
  EXPECT_NE(message(R"({"generator": {"room_size": "big"}})")
                .find("generator.room_size: must be a number"),
            std::string::npos);
  EXPECT_NE(message(R"({"primitives": [{"kind": "box", "position": [0, 0], "size": [1, 1, 1]}]})")
                .find("primitives[0].position"),
            std::string::npos);
  EXPECT_NE(
      message(R"({"primitives": [{"kind": "sphere", "position": [0, 0, 0], "size": [1, 1, 1]}]})")
          .find("primitives[0].kind"),
      std::string::npos);
  EXPECT_NE(
      message(R"({"primitives": [{"kind": "box", "position": [0, 0, 0], "size": [1, -1, 1]}]})")
          .find("primitives[0].size"),
      std::string::npos);
  EXPECT_NE(
      message(
          R"({"primitives": [{"kind": "box", "position": [0, 0, 0], "size": [1, 1, 1], "face_colors": [[1, 0, 0]]}]})")
          .find("primitives[0].face_colors"),
      std::string::npos);
  EXPECT_NE(
      message(
          R"({"primitives": [{"kind": "box", "position": [0, 0, 0], "size": [1, 1, 1], "object_id": 3},
                                       {"kind": "box", "position": [0, 0, 0], "size": [1, 1, 1], "object_id": 3}]})")
          .find("primitives[1].object_id"),
      std::string::npos);
  EXPECT_NE(message(R"({"ambient": 2, "generator": {}})").find("ambient"), std::string::npos);
  try {
    ReadSceneJson("/nonexistent/scene.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.json"), std::string::npos);
  }
}

// A camera in front of a single large box: analytic depth, ids, near-plane clipping.
TEST(SyntheticRender, AnalyticBoxDepthAndClipping) {
  Scene scene;
  Primitive wall;
  wall.kind = PrimitiveKind::kBox;
  wall.role = "wall";
  wall.size = {10, 10, 0.2};
  wall.T_world_primitive =
      Pose3(Eigen::Quaterniond::Identity(), {0, 0, 2.1});  // front face at z = 2
  wall.object_id = 3;
  wall.face_colors.assign(6, Eigen::Vector3d(0.5, 0.2, 0.1));
  wall.face_texture_seeds.assign(6, 11);
  scene.primitives.push_back(wall);
  // A box straddling the camera plane: must be clipped, not wrapped around.
  Primitive side = wall;
  side.object_id = 4;
  side.size = {0.2, 0.2, 2.0};
  side.T_world_primitive = Pose3(Eigen::Quaterniond::Identity(), {0.5, 0.0, 0.4});
  scene.primitives.push_back(side);
  PinholeCamera cam;
  const RenderedView v = RenderView(scene, cam, Pose3::Identity());
  int wall_pixels = 0, side_pixels = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const int id = v.object_ids.at<int>(y, x);
      if (id == 3) {
        ++wall_pixels;
        ASSERT_NEAR(v.depth.at<float>(y, x), 2.0f, 1e-6);
        const Eigen::Vector3d p = cam.Backproject(x, y, 2.0);
        ASSERT_NEAR(v.range.at<float>(y, x), p.norm(), 1e-5);
        ASSERT_EQ(v.face_ids.at<int>(y, x), 3 * 16 + 5);  // the -z face
        const cv::Vec3f n = v.normal_camera.at<cv::Vec3f>(y, x);
        ASSERT_NEAR(n[2], -1.0f, 1e-6);
      } else if (id == 4) {
        ++side_pixels;
        // The -x face of the side box is the plane x = 0.4.
        const float z = v.depth.at<float>(y, x);
        ASSERT_GE(z, 0.05f - 1e-6);
        if (v.face_ids.at<int>(y, x) == 4 * 16 + 1) {
          ASSERT_NEAR(cam.Backproject(x, y, z).x(), 0.4, 1e-5);
        }
      } else {
        ASSERT_EQ(id, 0);
      }
    }
  EXPECT_GT(wall_pixels, 1000);
  EXPECT_GT(side_pixels, 1000);
  // Pixels to the right of the side box's projection are hidden by it (it is in front).
  EXPECT_EQ(v.object_ids.at<int>(240, 639), 4);
}

TEST(SyntheticRender, DeterministicAndTextured) {
  PinholeCamera cam;
  TrajectoryOptions to;
  to.frames = 1;
  const Pose3 T = TraverseTrajectory(6.0, to).front().T_world_body;
  const RenderedView a = RenderView(DefaultScene(), cam, T), b = RenderView(DefaultScene(), cam, T);
  EXPECT_TRUE(SameMat(a.color, b.color));
  EXPECT_TRUE(SameMat(a.depth, b.depth));
  EXPECT_TRUE(SameMat(a.albedo, b.albedo));
  EXPECT_TRUE(SameMat(a.object_ids, b.object_ids));
  // Every pixel sees something and SIFT finds plenty of keypoints.
  EXPECT_EQ(cv::countNonZero(a.depth > 0), cam.width * cam.height);
  cv::Mat grey;
  cv::cvtColor(a.color, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::KeyPoint> keypoints;
  cv::SIFT::create()->detect(grey, keypoints);
  std::printf("SIFT keypoints on the first traverse frame: %zu\n", keypoints.size());
  EXPECT_GT(keypoints.size(), 800u);
  // Many distinct objects and faces in view.
  std::vector<int> ids(a.object_ids.begin<int>(), a.object_ids.end<int>());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::printf("objects in view: %zu\n", ids.size());
  EXPECT_GT(ids.size(), 25u);
}

// Ground-truth depth and poses reproject exactly between frames. For each pixel of A, its surface
// point is moved into B; at B's nearest pixel, the depth B should see is the intersection of that
// pixel's ray with the plane through the point (A's normal) - exact for planar faces, so only box
// faces are compared (cylinder sides are shaded with smooth normals).
void CheckReprojection(const Trajectory& traj, std::size_t ia, std::size_t ib) {
  const Scene& scene = DefaultScene();
  PinholeCamera cam;
  const RenderedView A = RenderView(scene, cam, traj[ia].T_world_body);
  const RenderedView B = RenderView(scene, cam, traj[ib].T_world_body);
  const Pose3 T_B_A = traj[ib].T_world_body.inverse() * traj[ia].T_world_body;
  const Eigen::Matrix3d R = T_B_A.rotation_matrix();
  std::vector<bool> is_box(100000, false);
  for (const auto& p : scene.primitives) is_box[p.object_id] = p.kind == PrimitiveKind::kBox;
  std::vector<double> errors, nearest_errors;
  for (int y = 0; y < cam.height; y += 2)
    for (int x = 0; x < cam.width; x += 2) {
      const double z = A.depth.at<float>(y, x);
      const int id = A.object_ids.at<int>(y, x);
      if (!(z > 0) || !is_box[id]) continue;
      const Eigen::Vector3d pb = T_B_A * cam.Backproject(x, y, z);
      if (pb.z() <= 0.1) continue;
      const Eigen::Vector2d uv = cam.Project(pb);
      const int u = static_cast<int>(std::lround(uv.x())),
                v = static_cast<int>(std::lround(uv.y()));
      if (u < 0 || v < 0 || u >= cam.width || v >= cam.height) continue;
      if (B.face_ids.at<int>(v, u) != A.face_ids.at<int>(y, x)) continue;
      const double zb = B.depth.at<float>(v, u);
      if (std::abs(zb - pb.z()) > 0.05) continue;  // occlusion gate
      const cv::Vec3f na = A.normal_camera.at<cv::Vec3f>(y, x);
      const Eigen::Vector3d nb = R * Eigen::Vector3d(na[0], na[1], na[2]);
      const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const double z_pred = nb.dot(pb) / nb.dot(ray);
      errors.push_back(std::abs(z_pred - zb));
      nearest_errors.push_back(std::abs(pb.z() - zb));
    }
  ASSERT_GT(errors.size(), 10000u);
  const double median = Percentile(errors, 0.5), p90 = Percentile(errors, 0.9);
  std::printf(
      "reprojection %zu -> %zu: %zu pixels, |dz| median %.2e p90 %.2e m (nearest pixel without the "
      "plane: median %.2e p90 %.2e)\n",
      ia, ib, errors.size(), median, p90, Percentile(nearest_errors, 0.5),
      Percentile(nearest_errors, 0.9));
  EXPECT_LT(median, 1e-4);
  EXPECT_LT(p90, 1e-4);
}

TEST(SyntheticRender, GroundTruthReprojectsExactlyTraverse) {
  TrajectoryOptions to;
  to.frames = 300;
  const Trajectory traj = TraverseTrajectory(6.0, to);
  CheckReprojection(traj, 0, 150);
  CheckReprojection(traj, 299, 10);
}

TEST(SyntheticRender, GroundTruthReprojectsExactlyLoop) {
  TrajectoryOptions to;
  to.frames = 300;
  const Trajectory traj = LoopTrajectory(6.0, to);
  CheckReprojection(traj, 0, 4);
  CheckReprojection(traj, 20, 26);
}

TEST(SyntheticTrajectory, TraverseStaysInWorkingRange) {
  PinholeCamera cam;
  TrajectoryOptions to;
  to.frames = 300;
  const Trajectory traj = TraverseTrajectory(6.0, to);
  ASSERT_EQ(traj.size(), 300u);
  // Speed 15 mm/s at 30 fps.
  const double travelled =
      (traj.back().T_world_body.translation - traj.front().T_world_body.translation)
          .head<2>()
          .norm();
  EXPECT_NEAR(travelled / (traj.back().timestamp - traj.front().timestamp), 0.015, 0.002);
  RenderOptions ro;
  ro.shade = false;
  double lo = 1e9, hi = 0, worst_in_range = 1.0;
  for (std::size_t i = 0; i < traj.size(); i += 3) {
    const RenderedView v = RenderView(DefaultScene(), cam, traj[i].T_world_body, ro);
    std::vector<double> d;
    std::size_t inside = 0;
    for (auto it = v.depth.begin<float>(); it != v.depth.end<float>(); ++it)
      if (*it > 0) {
        d.push_back(*it);
        inside += (*it >= 0.7 && *it <= 1.4);
      }
    const double median = Percentile(d, 0.5);
    lo = std::min(lo, median);
    hi = std::max(hi, median);
    worst_in_range = std::min(worst_in_range, static_cast<double>(inside) / d.size());
    ASSERT_GE(median, 0.7) << "frame " << i;
    ASSERT_LE(median, 1.4) << "frame " << i;
  }
  std::printf("traverse median depth %.3f-%.3f m; worst fraction of pixels in 0.7-1.4 m: %.3f\n",
              lo, hi, worst_in_range);
  EXPECT_GT(worst_in_range, 0.9);
}

TEST(SyntheticTrajectory, LoopRevisitsItsStart) {
  TrajectoryOptions to;
  to.frames = 300;
  const Trajectory traj = LoopTrajectory(6.0, to);
  const Pose3& start = traj.front().T_world_body;
  double best = 1e9;
  std::size_t best_i = 0;
  for (std::size_t i = 200; i < traj.size(); ++i) {
    const Pose3 d = start.inverse() * traj[i].T_world_body;
    const double score = d.translation.norm() + d.angle();
    if (score < best) {
      best = score;
      best_i = i;
    }
  }
  EXPECT_LT(best, 0.05) << "closest return at frame " << best_i;
  EXPECT_GT(best_i, 250u);
  // Consecutive frames: bounded steps.
  for (std::size_t i = 1; i < traj.size(); ++i) {
    const Pose3 d = traj[i - 1].T_world_body.inverse() * traj[i].T_world_body;
    ASSERT_LT(d.translation.norm(), 0.08);
    ASSERT_LT(d.angle(), 0.1);
  }
}

TEST(SyntheticTrajectory, TumFileIsThinnedAndAnchored) {
  const fs::path path = fs::temp_directory_path() / "cairn_synth_traj.txt";
  {
    std::ofstream out(path);
    out << "# test\n";
    for (int i = 0; i < 100; ++i)
      out << 1000.0 + i * 0.01 << " " << 1.0 + 0.001 * i << " 2 3 0 0 0 1\n";
  }
  TrajectoryOptions to;
  to.frames = 5;
  const Trajectory t = MakeTrajectory(path.string(), 6.0, to);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_NEAR(t[1].timestamp - t[0].timestamp, 0.04, 1e-9);  // 100 Hz thinned to >= 1/30 s
  TrajectoryOptions one;
  one.frames = 1;
  const Pose3 start = TraverseTrajectory(6.0, one).front().T_world_body;
  EXPECT_LT((t[0].T_world_body.translation - start.translation).norm(), 1e-9);
  // The relative motion is kept: 4 mm along the file's x, expressed in the first camera frame.
  const Pose3 rel = t[0].T_world_body.inverse() * t[1].T_world_body;
  EXPECT_NEAR(rel.translation.x(), 0.004, 1e-9);
  to.anchor = false;
  EXPECT_NEAR(MakeTrajectory(path.string(), 6.0, to)[0].T_world_body.translation.x(), 1.0, 1e-12);
  EXPECT_THROW(MakeTrajectory("/nonexistent/traj.txt", 6.0, to), InputError);
}

}  // namespace
}  // namespace cairn::synthetic

namespace cairn::synthetic {
namespace {

// The spread of the albedo inside each face (the standard deviation of its pixels, averaged
// over the faces with at least 200 pixels).
double MeanFaceSpread(const RenderedView& view) {
  std::map<int, std::vector<cv::Vec3f>> by_face;
  for (int v = 0; v < view.albedo.rows; ++v)
    for (int u = 0; u < view.albedo.cols; ++u)
      if (view.face_ids.at<int>(v, u) > 0)
        by_face[view.face_ids.at<int>(v, u)].push_back(view.albedo.at<cv::Vec3f>(v, u));
  double sum = 0.0;
  int faces = 0;
  for (const auto& [id, pixels] : by_face) {
    if (pixels.size() < 200) continue;
    cv::Scalar mean, sd;
    cv::meanStdDev(pixels, mean, sd);
    sum += (sd[0] + sd[1] + sd[2]) / 3.0;
    ++faces;
  }
  return faces ? sum / faces : 0.0;
}

TEST(SyntheticScene, TextureContrastScalesTheTexturesAndRoundTrips) {
  Scene scene = GenerateRubbleScene(SceneOptions{});
  const PinholeCamera cam = SyntheticCamera(160, 120, SensorModel::kNone);
  TrajectoryOptions to;
  to.frames = 1;
  const Pose3 T = TraverseTrajectory(6.0, to).front().T_world_body;
  const double full = MeanFaceSpread(RenderView(scene, cam, T));
  scene.texture_contrast = 0.3;
  const double mild = MeanFaceSpread(RenderView(scene, cam, T));
  scene.texture_contrast = 0.0;
  const double plain = MeanFaceSpread(RenderView(scene, cam, T));
  EXPECT_GT(full, 0.05);
  EXPECT_LT(mild, 0.5 * full);
  EXPECT_LT(plain, 1e-4);
  scene.texture_contrast = 0.3;
  const Scene back = ParseSceneJson(SceneJsonText(scene), "contrast.json");
  EXPECT_DOUBLE_EQ(back.texture_contrast, 0.3);
  EXPECT_THROW(ParseSceneJson(R"({"generator": {"seed": 1}, "texture_contrast": 1.5})", "c.json"),
               InputError);
}

TEST(SyntheticScene, EveryShippedSceneFileParses) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(CAIRN_SOURCE_DIR) + "/datasets/synthetic")) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    EXPECT_NO_THROW(ReadSceneJson(entry.path().string())) << entry.path();
  }
  EXPECT_GE(files, 5);
}

}  // namespace
}  // namespace cairn::synthetic

namespace cairn::synthetic {
namespace {

TEST(SyntheticSequence, RelightingChangesOnlyTheFramesFromItsFrameOn) {
  const Scene scene = GenerateRubbleScene(SceneOptions{});
  TrajectoryOptions to;
  to.frames = 4;
  const Trajectory trajectory = TraverseTrajectory(scene.room_size, to);
  SequenceOptions plain;
  plain.camera = SyntheticCamera(160, 120, SensorModel::kNone);
  SequenceOptions relit = plain;
  Relighting r;
  r.from_frame = 2;
  r.light_direction_world = Eigen::Vector3d(-0.6, 0.4, -0.5);
  r.ambient = 0.2;
  relit.relight = r;
  const SyntheticSource a(scene, trajectory, plain), b(scene, trajectory, relit);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const SimulatedFrame fa = a.FrameAt(i), fb = b.FrameAt(i);
    const double difference = cv::norm(fa.frame.image, fb.frame.image, cv::NORM_L1);
    if (i < r.from_frame)
      EXPECT_EQ(difference, 0.0) << i;
    else
      EXPECT_GT(difference, 1000.0) << i;
    EXPECT_EQ(cv::norm(fa.frame.depth, fb.frame.depth, cv::NORM_L1), 0.0) << "geometry unchanged";
  }
  r.ambient = 1.5;
  relit.relight = r;
  EXPECT_THROW(SceneForFrame(scene, relit, 3), InputError);
  EXPECT_NO_THROW(SceneForFrame(scene, relit, 1)) << "before the change nothing is relit";
}

}  // namespace
}  // namespace cairn::synthetic
