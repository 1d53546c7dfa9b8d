#include "cairn/frontend/tum_rgbd_source.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "cairn/frontend/camera_io.h"
#include "cairn/graph/error.h"
#include "cairn/graph/trajectory.h"
#include "common/test_data.h"

namespace cairn {
namespace {

namespace fs = std::filesystem;
const char* kFr1 = "rgbd/tum_fr1_xyz_first37/rgb.txt";

fs::path Fr1Folder() { return test::SharedFile(kFr1).parent_path(); }

TEST(TumRgbdSource, Fr1XyzAssociatesLikeAssociatePy) {
  CAIRN_REQUIRE_SHARED(kFr1);
  TumRgbdOptions o;
  o.use_associations_file = false;
  TumRgbdSource source(Fr1Folder().string(), o);
  EXPECT_FALSE(source.UsedAssociationsFile());
  ASSERT_EQ(source.Size(), 32u);
  double largest = 0.0;
  for (const auto& e : source.Entries())
    largest = std::max(largest, std::abs(e.rgb_timestamp - e.depth_timestamp));
  EXPECT_LT(largest, 0.02);
  EXPECT_NEAR(largest, 0.0172, 0.0005);  // SOURCES.md: largest |dt| 0.0172 s

  // The same pairs as the folder's associations.txt.
  TumRgbdSource with_file(Fr1Folder().string());
  EXPECT_TRUE(with_file.UsedAssociationsFile());
  ASSERT_EQ(with_file.Size(), source.Size());
  for (std::size_t i = 0; i < source.Size(); ++i) {
    EXPECT_EQ(with_file.Entries()[i].rgb_file, source.Entries()[i].rgb_file);
    EXPECT_EQ(with_file.Entries()[i].depth_file, source.Entries()[i].depth_file);
  }
}

TEST(TumRgbdSource, Fr1XyzIntrinsicsGuessAndFrames) {
  CAIRN_REQUIRE_SHARED(kFr1);
  TumRgbdSource source(Fr1Folder().string());
  EXPECT_EQ(source.IntrinsicsSource().rfind("fr1", 0), 0u) << source.IntrinsicsSource();
  EXPECT_DOUBLE_EQ(source.Camera().fx, PinholeCamera::TumPreset("fr1")->fx);
  EXPECT_DOUBLE_EQ(source.DepthScale(), 5000.0);
  EXPECT_TRUE(source.HasGroundTruth());

  std::size_t n = 0;
  while (auto f = source.Next()) {
    ++n;
    ASSERT_EQ(f->image.type(), CV_8UC3);
    ASSERT_EQ(f->depth.type(), CV_32FC1);
    ASSERT_EQ(f->image.size(), cv::Size(640, 480));
    ASSERT_NE(source.LastTruth(), nullptr) << f->source;
    ASSERT_TRUE(source.LastTruth()->T_world_camera.has_value()) << f->source;
    if (n == 1) {
      double lo = 1e9, hi = 0.0;
      std::size_t valid = 0;
      for (int v = 0; v < f->depth.rows; ++v)
        for (int u = 0; u < f->depth.cols; ++u) {
          const float z = f->depth.at<float>(v, u);
          if (z > 0.0f) {
            ++valid;
            lo = std::min<double>(lo, z);
            hi = std::max<double>(hi, z);
          }
        }
      const double fraction = static_cast<double>(valid) / (640.0 * 480.0);
      EXPECT_GT(fraction, 0.7);  // SOURCES.md: 72.9 % .. 74.8 %
      EXPECT_GT(lo, 0.5);        // 0.568 .. 3.884 m over the folder
      EXPECT_LT(hi, 4.0);
    }
  }
  EXPECT_EQ(n, 32u);

  TumRgbdOptions ros;
  ros.intrinsics = "ros-default";
  EXPECT_DOUBLE_EQ(TumRgbdSource(Fr1Folder().string(), ros).Camera().fx, 525.0);
}

struct DepthCheck {
  double median_mm = 0.0;
  double within_gate = 0.0;  // fraction of compared pixels with |diff| < 5 cm
  std::size_t compared = 0;
};

// Back-projects A's depth, moves it by T_B^-1 T_A, projects into B and compares with B's depth.
DepthCheck CompareDepth(const Frame& a, const Frame& b, const Pose3& T_wa, const Pose3& T_wb) {
  const Pose3 T_ba = T_wb.inverse() * T_wa;
  const PinholeCamera& cam = a.camera;
  std::vector<double> gated;
  std::size_t compared = 0;
  for (int v = 0; v < a.depth.rows; v += 2)
    for (int u = 0; u < a.depth.cols; u += 2) {
      const float za = a.depth.at<float>(v, u);
      if (!(za > 0.0f)) continue;
      const Eigen::Vector3d pb = T_ba * cam.Backproject(u, v, za);
      if (pb.z() <= 0.1) continue;
      const Eigen::Vector2d px = cam.Project(pb);
      const int ub = static_cast<int>(std::lround(px.x()));
      const int vb = static_cast<int>(std::lround(px.y()));
      if (ub < 0 || vb < 0 || ub >= b.depth.cols || vb >= b.depth.rows) continue;
      const float zb = b.depth.at<float>(vb, ub);
      if (!(zb > 0.0f)) continue;
      ++compared;
      const double d = std::abs(zb - pb.z());
      if (d < 0.05) gated.push_back(d);
    }
  DepthCheck r;
  r.compared = compared;
  if (gated.empty()) return r;
  std::nth_element(gated.begin(), gated.begin() + gated.size() / 2, gated.end());
  r.median_mm = 1000.0 * gated[gated.size() / 2];
  r.within_gate = static_cast<double>(gated.size()) / static_cast<double>(compared);
  return r;
}

// Linear/slerp interpolation of the ground truth at time t.
Pose3 Interpolate(const Trajectory& gt, double t) {
  auto it = std::lower_bound(gt.begin(), gt.end(), t,
                             [](const StampedPose& p, double s) { return p.timestamp < s; });
  if (it == gt.begin()) return it->T_world_body;
  if (it == gt.end()) return gt.back().T_world_body;
  const StampedPose& p1 = *it;
  const StampedPose& p0 = *(it - 1);
  const double w = (t - p0.timestamp) / (p1.timestamp - p0.timestamp);
  return Pose3(p0.T_world_body.rotation.slerp(w, p1.T_world_body.rotation),
               (1.0 - w) * p0.T_world_body.translation + w * p1.T_world_body.translation);
}

TEST(TumRgbdSource, Fr1XyzDepthScaleAgreesWithGroundTruthMotion) {
  CAIRN_REQUIRE_SHARED(kFr1);
  fs::path gt_path = Fr1Folder() / "groundtruth.txt";
  if (!fs::exists(gt_path))
    gt_path = test::SharedFile(
        "rgbd/trajectories/groundtruth/rgbd_dataset_freiburg1_xyz-groundtruth.txt");
  ASSERT_TRUE(fs::exists(gt_path));
  TumRgbdOptions o;
  o.intrinsics = "fr1";
  o.use_associations_file = false;
  TumRgbdSource source(Fr1Folder().string(), o);
  ASSERT_EQ(source.Size(), 32u);
  const Trajectory gt = ReadTumTrajectory(gt_path.string());

  for (auto [ia, ib] : {std::pair<std::size_t, std::size_t>{0, 5}, {10, 16}, {0, 16}, {20, 31}}) {
    FrameTruth truth_a, truth_b;
    const Frame a = source.Load(ia, &truth_a);
    const Frame b = source.Load(ib, &truth_b);
    ASSERT_TRUE(truth_a.T_world_camera && truth_b.T_world_camera);
    // The poses attached by the source (nearest GT to the colour stamp).
    const DepthCheck attached =
        CompareDepth(a, b, *truth_a.T_world_camera, *truth_b.T_world_camera);
    // GT interpolated at the depth stamps (the depth image's own time).
    const DepthCheck at_depth =
        CompareDepth(a, b, Interpolate(gt, source.Entries()[ia].depth_timestamp),
                     Interpolate(gt, source.Entries()[ib].depth_timestamp));
    // Wrong scale (fr2's 5208) or no motion must be clearly worse.
    const DepthCheck identity = CompareDepth(a, b, Pose3::Identity(), Pose3::Identity());
    const double baseline =
        (truth_b.T_world_camera->translation - truth_a.T_world_camera->translation).norm();
    std::cout << "[ fr1/xyz ] pair " << ia << "->" << ib << " baseline " << baseline * 1000.0
              << " mm: median |dz| " << attached.median_mm << " mm (" << attached.within_gate * 100
              << " % of " << attached.compared << " within 5 cm; GT at depth stamps "
              << at_depth.median_mm << " mm, " << at_depth.within_gate * 100
              << " %; identity motion " << identity.median_mm << " mm, "
              << identity.within_gate * 100 << " %)\n";
    EXPECT_GT(attached.compared, 20000u);  // every 2nd pixel: at most 76800
    EXPECT_LT(attached.median_mm, 15.0);
    EXPECT_LT(at_depth.median_mm, 15.0);
    EXPECT_GT(attached.within_gate, 0.6);
    if (baseline > 0.1) {
      EXPECT_LT(identity.within_gate, attached.within_gate);
    }
  }
}

// ---- Bad input on small synthetic folders.

class TumBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::TempDir(std::string("tum_bad_") +
                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "rgb");
    fs::create_directories(dir_ / "depth");
    WriteRgb("rgb/1.000000.png", 8, 6);
    WriteRgb("rgb/2.000000.png", 8, 6);
    WriteDepth("depth/1.005000.png", 8, 6);
    WriteDepth("depth/2.005000.png", 8, 6);
    WriteText("rgb.txt", "# color images\n1.000000 rgb/1.000000.png\n2.000000 rgb/2.000000.png\n");
    WriteText("depth.txt",
              "# depth maps\n1.005000 depth/1.005000.png\n2.005000 depth/2.005000.png\n");
    PinholeCamera c;
    c.width = 8;
    c.height = 6;
    c.fx = c.fy = 10.0;
    c.cx = 3.5;
    c.cy = 2.5;
    WriteCameraJson((dir_ / "camera.json").string(), c);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void WriteRgb(const std::string& rel, int w, int h) {
    cv::Mat m(h, w, CV_8UC3, cv::Scalar(10, 200, 30));
    ASSERT_TRUE(cv::imwrite((dir_ / rel).string(), m));
  }
  void WriteDepth(const std::string& rel, int w, int h, int type = CV_16UC1) {
    cv::Mat m(h, w, type, cv::Scalar(type == CV_16UC1 ? 5000 : 50));
    m.at<std::uint16_t>(0, 0) = 0;
    if (type == CV_16UC1) m.at<std::uint16_t>(0, 1) = 10000;
    ASSERT_TRUE(cv::imwrite((dir_ / rel).string(), m));
  }
  void WriteText(const std::string& rel, const std::string& text) {
    std::ofstream(dir_ / rel) << text;
  }
  // The InputError message of `f` ("" if it does not throw one).
  template <typename F>
  static std::string ErrorOf(F&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("WRONG EXCEPTION TYPE: ") + e.what();
    }
    return "";
  }
  std::string Path(const std::string& rel) const { return (dir_ / rel).string(); }

  fs::path dir_;
};

#define EXPECT_CONTAINS(haystack, needle)                          \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) \
      << "expected '" << (needle) << "' in '" << (haystack) << "'"

TEST_F(TumBadInput, GoodFolderLoads) {
  TumRgbdSource source(dir_.string());
  EXPECT_EQ(source.IntrinsicsSource().rfind("camera.json", 0), 0u);
  ASSERT_EQ(source.Size(), 2u);
  const Frame f = *source.Next();
  EXPECT_DOUBLE_EQ(f.timestamp, 1.0);
  EXPECT_EQ(f.image.type(), CV_8UC3);
  EXPECT_FLOAT_EQ(f.depth.at<float>(1, 1), 1.0f);  // 5000 / 5000 per metre
  EXPECT_FLOAT_EQ(f.depth.at<float>(0, 1), 2.0f);
  EXPECT_FLOAT_EQ(f.depth.at<float>(0, 0), 0.0f);  // 0 stays "no data"
  EXPECT_EQ(source.LastTruth(), nullptr) << "no groundtruth.txt, no synthetic extras";
  TumRgbdOptions scale;
  scale.depth_scale = 1000.0;
  EXPECT_FLOAT_EQ(TumRgbdSource(dir_.string(), scale).Load(0).depth.at<float>(1, 1), 5.0f);
}

TEST_F(TumBadInput, SyntheticExtrasAndGroundTruthAreAttached) {
  fs::create_directories(dir_ / "depth_gt");
  fs::create_directories(dir_ / "ids");
  cv::Mat gt(6, 8, CV_32FC1, cv::Scalar(1.25f));
  ASSERT_TRUE(cv::imwrite(Path("depth_gt/1.005000.tiff"), gt));
  cv::Mat ids(6, 8, CV_32SC1, cv::Scalar(7));
  const bool ids_written = cv::imwrite(Path("ids/1.005000.tiff"), ids);
  WriteText("groundtruth.txt", "# gt\n0.99 1 2 3 0 0 0 1\n2.5 4 5 6 0 0 0 1\n");
  TumRgbdSource source(dir_.string());
  FrameTruth truth;
  source.Load(0, &truth);
  ASSERT_EQ(truth.depth.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(truth.depth.at<float>(2, 3), 1.25f);
  if (ids_written) {
    ASSERT_EQ(truth.object_ids.type(), CV_32SC1);
    EXPECT_EQ(truth.object_ids.at<int>(2, 3), 7);
  }
  ASSERT_TRUE(truth.T_world_camera.has_value());
  EXPECT_DOUBLE_EQ(truth.T_world_camera->translation.x(), 1.0);
  // Next() hands out the same truth beside the frame.
  ASSERT_TRUE(source.Next().has_value());
  ASSERT_NE(source.LastTruth(), nullptr);
  EXPECT_DOUBLE_EQ(source.LastTruth()->T_world_camera->translation.x(), 1.0);
  EXPECT_FLOAT_EQ(source.LastTruth()->depth.at<float>(2, 3), 1.25f);
  // Frame 2 (t = 2.0) has no ground truth within 0.02 s and no extras.
  FrameTruth none;
  source.Load(1, &none);
  EXPECT_FALSE(none.T_world_camera.has_value());
  EXPECT_TRUE(none.depth.empty());
  ASSERT_TRUE(source.Next().has_value());
  EXPECT_EQ(source.LastTruth(), nullptr);
}

TEST_F(TumBadInput, MissingImage) {
  fs::remove(dir_ / "rgb/2.000000.png");
  TumRgbdSource source(dir_.string());
  const std::string e = ErrorOf([&] { source.Load(1); });
  EXPECT_CONTAINS(e, Path("rgb/2.000000.png"));
  EXPECT_CONTAINS(e, "missing colour image");
  fs::remove(dir_ / "depth/1.005000.png");
  const std::string d = ErrorOf([&] { source.Load(0); });
  EXPECT_CONTAINS(d, Path("depth/1.005000.png"));
  EXPECT_CONTAINS(d, "missing depth image");
}

TEST_F(TumBadInput, UnreadableImage) {
  WriteText("depth/1.005000.png", "this is not a png");
  const std::string e = ErrorOf([&] { TumRgbdSource(dir_.string()).Load(0); });
  EXPECT_CONTAINS(e, Path("depth/1.005000.png"));
  EXPECT_CONTAINS(e, "unreadable depth image");
}

TEST_F(TumBadInput, EightBitDepth) {
  WriteDepth("depth/1.005000.png", 8, 6, CV_8UC1);
  const std::string e = ErrorOf([&] { TumRgbdSource(dir_.string()).Load(0); });
  EXPECT_CONTAINS(e, Path("depth/1.005000.png"));
  EXPECT_CONTAINS(e, "16-bit");
  EXPECT_CONTAINS(e, "8-bit");
}

TEST_F(TumBadInput, ColourDepthSizeMismatch) {
  WriteDepth("depth/2.005000.png", 10, 6);
  const std::string e = ErrorOf([&] { TumRgbdSource(dir_.string()).Load(1); });
  EXPECT_CONTAINS(e, Path("depth/2.005000.png"));
  EXPECT_CONTAINS(e, "10x6");
  EXPECT_CONTAINS(e, "8x6");
}

TEST_F(TumBadInput, ImageSizeDiffersFromCamera) {
  TumRgbdOptions o;
  o.intrinsics = "fr1";  // 640x480
  const std::string e = ErrorOf([&] { TumRgbdSource(dir_.string(), o).Load(0); });
  EXPECT_CONTAINS(e, "640x480");
  EXPECT_CONTAINS(e, "camera");
}

TEST_F(TumBadInput, EmptyList) {
  WriteText("rgb.txt", "# color images\n# timestamp filename\n\n");
  const std::string e = ErrorOf([&] { TumRgbdSource{dir_.string()}; });
  EXPECT_CONTAINS(e, Path("rgb.txt"));
  EXPECT_CONTAINS(e, "empty");
}

TEST_F(TumBadInput, UnsortedList) {
  WriteText("depth.txt",
            "# depth maps\n2.005000 depth/2.005000.png\n1.005000 depth/1.005000.png\n");
  const std::string e = ErrorOf([&] { TumRgbdSource{dir_.string()}; });
  EXPECT_CONTAINS(e, Path("depth.txt") + ":3:");
  EXPECT_CONTAINS(e, "not sorted");
}

TEST_F(TumBadInput, MalformedListLines) {
  WriteText("rgb.txt", "1.0 rgb/1.000000.png\nabc rgb/2.000000.png\n");
  EXPECT_CONTAINS(ErrorOf([&] { TumRgbdSource{dir_.string()}; }), Path("rgb.txt") + ":2:");
  WriteText("rgb.txt", "1.0 rgb/1.000000.png extra\n");
  EXPECT_CONTAINS(ErrorOf([&] { TumRgbdSource{dir_.string()}; }), Path("rgb.txt") + ":1:");
  WriteText("associations.txt", "1.0 rgb/1.000000.png 1.005\n");
  EXPECT_CONTAINS(ErrorOf([&] { TumRgbdSource{dir_.string()}; }), Path("associations.txt") + ":1:");
}

TEST_F(TumBadInput, MissingList) {
  fs::remove(dir_ / "depth.txt");
  EXPECT_CONTAINS(ErrorOf([&] { TumRgbdSource{dir_.string()}; }), Path("depth.txt"));
  EXPECT_CONTAINS(ErrorOf([&] { TumRgbdSource{Path("nope")}; }), Path("nope"));
}

TEST_F(TumBadInput, NonPositiveFocalLength) {
  WriteText("camera.json",
            R"({"camera": {"width": 8, "height": 6, "fx": 0, "fy": 10, "cx": 3.5, "cy": 2.5}})");
  const std::string e = ErrorOf([&] { TumRgbdSource{dir_.string()}; });
  EXPECT_CONTAINS(e, Path("camera.json"));
  EXPECT_CONTAINS(e, "camera.fx must be positive");
}

TEST_F(TumBadInput, UnknownIntrinsicsName) {
  TumRgbdOptions o;
  o.intrinsics = "fr9";
  EXPECT_CONTAINS(ErrorOf([&] { TumRgbdSource(dir_.string(), o); }), "fr9");
}

TEST_F(TumBadInput, NoPairsWithinWindow) {
  WriteText("depth.txt", "1.5 depth/1.005000.png\n");
  EXPECT_CONTAINS(ErrorOf([&] { TumRgbdSource{dir_.string()}; }), "no rgb/depth pairs");
}

}  // namespace
}  // namespace cairn

namespace cairn {
namespace {

TEST_F(TumBadInput, IntrinsicsGuessFromFolderNameAndHeader) {
  fs::remove(dir_ / "camera.json");
  {
    TumRgbdSource s(dir_.string());  // no camera.json, no freiburg name
    EXPECT_EQ(s.IntrinsicsSource().rfind("ros-default", 0), 0u) << s.IntrinsicsSource();
  }
  WriteText("rgb.txt",
            "# color images\n# file: 'rgbd_dataset_freiburg3_long_office.bag'\n"
            "1.000000 rgb/1.000000.png\n");
  {
    TumRgbdSource s(dir_.string());
    EXPECT_EQ(s.IntrinsicsSource().rfind("fr3", 0), 0u) << s.IntrinsicsSource();
    EXPECT_DOUBLE_EQ(s.Camera().fx, 535.4);
  }
  const fs::path named = dir_ / "rgbd_dataset_freiburg2_desk";
  fs::create_directories(named);
  for (const char* f : {"rgb.txt", "depth.txt"}) fs::copy_file(dir_ / f, named / f);
  TumRgbdSource s((named.string() + "/"));
  EXPECT_EQ(s.IntrinsicsSource().rfind("fr2", 0), 0u) << s.IntrinsicsSource();
}

}  // namespace
}  // namespace cairn
