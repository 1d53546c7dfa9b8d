// Three-step phase decoding (seed 000 Eqs. 1-3), unwrapping and triangulation on analytic patterns.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "cairn/frontend/structured_light.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
using ::testing::HasSubstr;

// Analytic fringe images of the plane n . X = d (camera frame) seen by the rig: I_k = A + B (0.5 +
// 0.5 cos(2 pi u_p / P + (k - 2) 2 pi / 3)), float, no noise. Also the true depth.
struct PlaneImages {
  std::vector<cv::Mat> images;
  cv::Mat depth;
};
PlaneImages RenderPlane(const ProjectorCalibration& cal, const Eigen::Vector3d& n, double d,
                        double A = 30.0, double B = 150.0) {
  const int W = cal.camera.width, H = cal.camera.height;
  PlaneImages out;
  out.depth = cv::Mat::zeros(H, W, CV_32FC1);
  for (std::size_t i = 0; i < 3 * cal.periods.size(); ++i)
    out.images.emplace_back(H, W, CV_32FC1, cv::Scalar(A));
  const Pose3 T_pc = cal.T_camera_projector.inverse();
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector3d r((u - cal.camera.cx) / cal.camera.fx,
                              (v - cal.camera.cy) / cal.camera.fy, 1.0);
      const double z = d / n.dot(r);
      const Eigen::Vector3d Pp = T_pc * (r * z);
      const double up = cal.projector.fx * Pp.x() / Pp.z() + cal.projector.cx;
      const double vp = cal.projector.fy * Pp.y() / Pp.z() + cal.projector.cy;
      if (up < -0.5 || up > cal.projector.width - 0.5 || vp < -0.5 ||
          vp > cal.projector.height - 0.5)
        continue;
      out.depth.at<float>(v, u) = static_cast<float>(z);
      for (std::size_t g = 0; g < cal.periods.size(); ++g)
        for (int k = 1; k <= 3; ++k)
          out.images[3 * g + k - 1].at<float>(v, u) = static_cast<float>(
              A +
              B * (0.5 + 0.5 * std::cos(kTwoPi * up / cal.periods[g] + (k - 2) * kTwoPi / 3.0)));
    }
  return out;
}

TEST(StructuredLightDecode, ThreeStepEquationsAreExactOnNoiseFreePatterns) {
  const int W = 200, H = 50;
  cv::Mat i1(H, W, CV_32FC1), i2(H, W, CV_32FC1), i3(H, W, CV_32FC1), tex(H, W, CV_32FC1),
      mod(H, W, CV_32FC1), phase(H, W, CV_32FC1);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double t = 40.0 + u * 0.5 + v;       // I'
      const double m = 5.0 + 0.3 * u + 0.2 * v;  // I''
      double phi = -kPi + kTwoPi * (u + 0.37 * v + 0.5) / W;
      phi = std::remainder(phi, kTwoPi);
      i1.at<float>(v, u) = static_cast<float>(t + m * std::cos(phi - kTwoPi / 3.0));
      i2.at<float>(v, u) = static_cast<float>(t + m * std::cos(phi));
      i3.at<float>(v, u) = static_cast<float>(t + m * std::cos(phi + kTwoPi / 3.0));
      tex.at<float>(v, u) = static_cast<float>(t);
      mod.at<float>(v, u) = static_cast<float>(m);
      phase.at<float>(v, u) = static_cast<float>(phi);
    }
  const ThreeStepPhase p = ComputeThreeStepPhase(i1, i2, i3);
  double max_phase = 0, max_tex = 0, max_mod = 0;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double w = p.wrapped_phase.at<float>(v, u);
      EXPECT_GT(w, -kPi);
      EXPECT_LE(w, kPi);
      max_phase = std::max(max_phase, std::abs(std::remainder(w - phase.at<float>(v, u), kTwoPi)));
      max_tex = std::max<double>(
          max_tex, std::abs(p.texture.at<float>(v, u) - tex.at<float>(v, u)) / tex.at<float>(v, u));
      max_mod =
          std::max<double>(max_mod, std::abs(p.modulation.at<float>(v, u) - mod.at<float>(v, u)) /
                                        mod.at<float>(v, u));
    }
  EXPECT_LT(max_phase, 1e-5);
  EXPECT_LT(max_tex, 1e-6);  // float rounding of the inputs only
  EXPECT_LT(max_mod, 1e-5);
  // 8-bit inputs are accepted too and give the same I' on constant images.
  cv::Mat c8(4, 4, CV_8UC1, cv::Scalar(100));
  const ThreeStepPhase q = ComputeThreeStepPhase(c8, c8, c8);
  EXPECT_FLOAT_EQ(q.texture.at<float>(0, 0), 100.0f);
  EXPECT_FLOAT_EQ(q.modulation.at<float>(0, 0), 0.0f);
}

TEST(StructuredLightDecode, DefaultRigIsValidAndCoversTheWorkingRange) {
  const ProjectorCalibration cal = DefaultStructuredLightRig();
  std::string why;
  ASSERT_TRUE(cal.IsValid(&why)) << why;
  EXPECT_EQ(cal.periods.size(), 5u);
  // The optical axes cross at 1.05 m.
  const Eigen::Vector3d axis = cal.T_camera_projector.rotation_matrix().col(2);
  const double s = -cal.T_camera_projector.translation.x() / axis.x();
  EXPECT_NEAR(cal.T_camera_projector.translation.z() + s * axis.z(), 1.05, 1e-9);
  // Fronto-parallel walls at 0.7 and 1.4 m: most camera pixels are lit.
  for (double z : {0.7, 1.05, 1.4}) {
    const PlaneImages p = RenderPlane(cal, Eigen::Vector3d(0, 0, 1), z);
    EXPECT_GT(cv::countNonZero(p.depth) / double(p.depth.total()), z < 1.0 ? 0.85 : 0.95) << z;
  }
}

TEST(StructuredLightDecode, TriangulationIsExactOnAnAnalyticPlane) {
  const ProjectorCalibration cal = DefaultStructuredLightRig();
  for (const auto& [n, d] : std::vector<std::pair<Eigen::Vector3d, double>>{
           {Eigen::Vector3d(0, 0, 1), 1.0},
           {Eigen::Vector3d(0.3, -0.4, 1).normalized(), 0.9},
           {Eigen::Vector3d(-0.5, 0.2, 1).normalized(), 1.2}}) {
    const PlaneImages p = RenderPlane(cal, n, d);
    const DecodedFringes r = DecodeFringes(p.images, cal);
    int truth = 0, valid = 0;
    double max_err = 0.0, max_up_err = 0.0;
    for (int v = 0; v < p.depth.rows; ++v)
      for (int u = 0; u < p.depth.cols; ++u) {
        const float z = p.depth.at<float>(v, u);
        if (z <= 0.0f) {
          EXPECT_EQ(r.valid.at<unsigned char>(v, u), 0) << u << "," << v;
          continue;
        }
        ++truth;
        if (!r.valid.at<unsigned char>(v, u)) continue;
        ++valid;
        max_err = std::max(max_err, std::abs(double(r.depth.at<float>(v, u)) - z));
        // The unwrapped phase is the absolute phase of the finest period.
        const Eigen::Vector3d Pp =
            cal.T_camera_projector.inverse() * cal.camera.Backproject(u, v, z);
        const double up = cal.projector.fx * Pp.x() / Pp.z() + cal.projector.cx;
        max_up_err = std::max(
            max_up_err,
            std::abs(r.unwrapped_phase.at<float>(v, u) * cal.periods.back() / kTwoPi - up));
      }
    // Only the very edge of the projector image may be lost (its u_p is -0.5 / W - 0.5 exactly).
    EXPECT_GE(valid, truth - 2 * p.depth.rows) << n.transpose();
    EXPECT_LT(max_err, 1e-6) << n.transpose();
    EXPECT_LT(max_up_err, 1e-3) << n.transpose();  // float storage of the phase
    EXPECT_NEAR(cv::mean(r.texture, r.valid)[0], 30.0 + 75.0, 1e-3);
    EXPECT_NEAR(cv::mean(r.modulation, r.valid)[0], 75.0, 1e-3);
  }
}

TEST(StructuredLightDecode, TriangulateColumnInvertsTheProjection) {
  const ProjectorCalibration cal = DefaultStructuredLightRig();
  const FringeDecoder decoder(cal);
  const Pose3 T_pc = cal.T_camera_projector.inverse();
  for (double z : {0.7, 1.0, 1.4})
    for (double u : {10.0, 320.0, 633.25})
      for (double v : {5.0, 239.5, 470.0}) {
        const Eigen::Vector3d Pp = T_pc * cal.camera.Backproject(u, v, z);
        const double up = cal.projector.fx * Pp.x() / Pp.z() + cal.projector.cx;
        EXPECT_NEAR(decoder.TriangulateColumn(u, v, up), z, 1e-12);
      }
}

TEST(StructuredLightDecode, DistortedCameraIsUndistortedBeforeTriangulation) {
  ProjectorCalibration cal = DefaultStructuredLightRig();
  cal.camera.distortion = {0.1, -0.05, 0.001, -0.002, 0.0};
  const FringeDecoder decoder(cal);
  // A fronto-parallel plane at 1 m: the distorted pixel of each point must triangulate to 1 m.
  const Pose3 T_pc = cal.T_camera_projector.inverse();
  const double z = 1.0;
  for (double x : {-0.2, 0.0, 0.25})
    for (double y : {-0.15, 0.1}) {
      const Eigen::Vector3d P(x, y, z);
      const double r2 = x * x + y * y;
      const auto& k = cal.camera.distortion;
      const double radial = 1 + k[0] * r2 + k[1] * r2 * r2;
      const double xd = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
      const double yd = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
      const double u = cal.camera.fx * xd + cal.camera.cx, v = cal.camera.fy * yd + cal.camera.cy;
      const Eigen::Vector3d Pp = T_pc * P;
      const double up = cal.projector.fx * Pp.x() / Pp.z() + cal.projector.cx;
      EXPECT_NEAR(decoder.TriangulateColumn(u, v, up), z, 1e-6);
    }
}

TEST(StructuredLightDecode, LowModulationSaturationAndUnwrapInconsistencyAreInvalid) {
  const ProjectorCalibration cal = DefaultStructuredLightRig();
  PlaneImages p = RenderPlane(cal, Eigen::Vector3d(0, 0, 1), 1.0);
  const cv::Rect dark(100, 100, 40, 40), bright(300, 100, 40, 40), mixed(200, 300, 40, 40);
  // Low modulation: the fringes nearly vanish (I'' = 1.5 grey levels).
  for (auto& img : p.images) {
    cv::Mat roi = img(dark);
    roi = (roi - 30.0) * (3.0 / 150.0) + 30.0;
  }
  // Saturation: one image clips at 255.
  p.images[4](bright).setTo(255.0);
  // A mixed/specular pixel: the coarse phase disagrees with the finer ones by pi at the middle
  // level.
  {
    const cv::Mat i1 = p.images[0](mixed), i2 = p.images[1](mixed), i3 = p.images[2](mixed);
    const ThreeStepPhase ph = ComputeThreeStepPhase(i1.clone(), i2.clone(), i3.clone());
    for (int v = 0; v < mixed.height; ++v)
      for (int u = 0; u < mixed.width; ++u) {
        // Scaled by the period ratio at the next level this becomes pi: no fringe order fits.
        const double phi = ph.wrapped_phase.at<float>(v, u) + kPi * cal.periods[1] / cal.periods[0];
        const double t = ph.texture.at<float>(v, u), m = ph.modulation.at<float>(v, u);
        for (int k = 1; k <= 3; ++k)
          p.images[k - 1](mixed).at<float>(v, u) =
              static_cast<float>(t + m * std::cos(phi + (k - 2) * kTwoPi / 3.0));
      }
  }
  const DecodedFringes r = DecodeFringes(p.images, cal);
  EXPECT_EQ(cv::countNonZero(r.valid(dark)), 0);
  EXPECT_EQ(cv::countNonZero(r.valid(bright)), 0);
  EXPECT_EQ(cv::countNonZero(r.valid(mixed)), 0);
  EXPECT_EQ(cv::countNonZero(r.depth(dark)) + cv::countNonZero(r.depth(bright)) +
                cv::countNonZero(r.depth(mixed)),
            0);
  // Everything else on the plane stays valid.
  cv::Mat expected = p.depth > 0.0f;
  expected(dark).setTo(0);
  expected(bright).setTo(0);
  expected(mixed).setTo(0);
  EXPECT_GE(cv::countNonZero(r.valid), cv::countNonZero(expected) - 2 * p.depth.rows);
  // Depth outside the decode range is invalid too.
  DecodeOptions near_only;
  near_only.max_depth = 0.95;
  EXPECT_EQ(cv::countNonZero(DecodeFringes(p.images, cal, near_only).valid), 0);
}

TEST(StructuredLightDecode, SinglePeriodFallsBackToSpatialUnwrappingOnContinuousSurfaces) {
  ProjectorCalibration cal = DefaultStructuredLightRig();
  cal.periods = {32.0};
  DecodeOptions options;
  options.min_depth = 0.8;
  options.max_depth = 1.3;
  const PlaneImages p = RenderPlane(cal, Eigen::Vector3d(0.2, -0.1, 1).normalized(), 1.0);
  const DecodedFringes r = DecodeFringes(p.images, cal, options);
  int valid = 0;
  double max_err = 0.0;
  for (int v = 0; v < p.depth.rows; ++v)
    for (int u = 0; u < p.depth.cols; ++u)
      if (r.valid.at<unsigned char>(v, u)) {
        ++valid;
        max_err =
            std::max(max_err, std::abs(double(r.depth.at<float>(v, u)) - p.depth.at<float>(v, u)));
      }
  EXPECT_GT(valid, 0.9 * cv::countNonZero(p.depth));
  EXPECT_LT(max_err, 1e-6);
  // A single period covering the projector needs no unwrapping at all.
  cal.periods = {1200.0};
  const PlaneImages q = RenderPlane(cal, Eigen::Vector3d(0, 0, 1), 1.0);
  const DecodedFringes s = DecodeFringes(q.images, cal);
  EXPECT_GT(cv::countNonZero(s.valid), 0.9 * cv::countNonZero(q.depth));
}

TEST(StructuredLightDecode, BadInputThrows) {
  const ProjectorCalibration cal = DefaultStructuredLightRig();
  const PlaneImages p = RenderPlane(cal, Eigen::Vector3d(0, 0, 1), 1.0);
  auto message = [](const auto& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no InputError)");
  };
  std::vector<cv::Mat> eight(p.images.begin(), p.images.end() - 1);
  EXPECT_THAT(message([&] { DecodeFringes(eight, cal); }), HasSubstr("expected 15"));
  std::vector<cv::Mat> resized = p.images;
  resized[5] = cv::Mat(240, 320, CV_32FC1, cv::Scalar(0));
  EXPECT_THAT(message([&] { DecodeFringes(resized, cal); }),
              HasSubstr("fringe image 5: size 320x240"));
  std::vector<cv::Mat> colour = p.images;
  colour[0] = cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_THAT(message([&] { DecodeFringes(colour, cal); }), HasSubstr("single-channel"));
  EXPECT_THAT(
      message([&] { ComputeThreeStepPhase(p.images[0], p.images[1], cv::Mat(3, 3, CV_32FC1)); }),
      HasSubstr("sizes differ"));

  ProjectorCalibration bad = cal;
  bad.camera.fx = 0.0;
  EXPECT_THAT(message([&] { DecodeFringes(p.images, bad); }),
              HasSubstr("camera: fx must be a positive"));
  bad = cal;
  bad.projector.fy = -3.0;
  EXPECT_THAT(message([&] { DecodeFringes(p.images, bad); }), HasSubstr("projector: fy"));
  bad = cal;
  bad.periods = {1200.0, 343.0, 28.0, 98.0, 8.0};
  EXPECT_THAT(message([&] { DecodeFringes(p.images, bad); }), HasSubstr("periods[3]"));
  bad = cal;
  bad.periods = {600.0, 343.0, 98.0, 28.0, 8.0};
  EXPECT_THAT(message([&] { DecodeFringes(p.images, bad); }),
              HasSubstr("must cover the projector width"));
  bad = cal;
  bad.periods = {};
  EXPECT_THAT(message([&] { DecodeFringes(p.images, bad); }), HasSubstr("periods"));
  bad = cal;
  bad.T_camera_projector.translation.setZero();
  EXPECT_THAT(message([&] { DecodeFringes(p.images, bad); }), HasSubstr("no baseline"));
  bad = cal;
  bad.projector.distortion[0] = 0.1;
  EXPECT_THAT(message([&] { DecodeFringes(p.images, bad); }), HasSubstr("projector.distortion"));
  DecodeOptions options;
  options.min_depth = 2.0;
  options.max_depth = 1.0;
  EXPECT_THAT(message([&] { DecodeFringes(p.images, cal, options); }), HasSubstr("min_depth"));
}

TEST(StructuredLightCalibrationJson, RoundTripsAndNamesBadFields) {
  const ProjectorCalibration cal = DefaultStructuredLightRig();
  const std::string text = ProjectorCalibrationToJson(cal);
  const ProjectorCalibration back = ProjectorCalibrationFromJson(text, "block.json");
  EXPECT_EQ(back.camera.width, cal.camera.width);
  EXPECT_DOUBLE_EQ(back.projector.fx, cal.projector.fx);
  EXPECT_EQ(back.periods, cal.periods);
  EXPECT_TRUE(back.T_camera_projector.translation.isApprox(cal.T_camera_projector.translation));
  EXPECT_LT(back.T_camera_projector.rotation.angularDistance(cal.T_camera_projector.rotation),
            1e-12);
  // Embedded as the "projector" block of a camera.json.
  const std::string doc = "{\"fx\": 1, \"projector\": " + text + "}";
  EXPECT_EQ(ProjectorCalibrationFromJson(doc, "camera.json").periods, cal.periods);

  auto message = [](const std::string& json) {
    try {
      ProjectorCalibrationFromJson(json, "camera.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no InputError)");
  };
  EXPECT_THAT(message("{"), HasSubstr("camera.json: not valid JSON"));
  EXPECT_THAT(message("{\"fx\": 1}"), HasSubstr("camera.json: projector: missing"));
  std::string no_fx = text;
  no_fx.replace(no_fx.find("\"fx\""), 4, "\"fz\"");
  EXPECT_THAT(message("{\"projector\": " + no_fx + "}"),
              HasSubstr("camera.json: projector.camera.fx: missing"));
  std::string negative = text;
  negative.replace(negative.find("\"fx\": 600.0"), 11, "\"fx\": -600.0");
  EXPECT_THAT(message("{\"projector\": " + negative + "}"),
              HasSubstr("projector.camera: fx must be a positive"));
  std::string periods = text;
  periods.replace(periods.find("1200.0"), 6, "\"abc\"");
  EXPECT_THAT(message("{\"projector\": " + periods + "}"),
              HasSubstr("projector.periods[0]: expected a number"));

  const auto dir = std::filesystem::temp_directory_path() / "cairn_sl_json_test";
  std::filesystem::create_directories(dir);
  EXPECT_THROW(ReadProjectorCalibration((dir / "missing.json").string()), InputError);
}

}  // namespace
}  // namespace cairn
