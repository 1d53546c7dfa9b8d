// Fringe simulation on a synthetic scene and the camera/projector visibility mask.

#include "cairn/datasets/synthetic/structured_light.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "cairn/datasets/synthetic/noise.h"
#include "cairn/datasets/synthetic/renderer.h"
#include "cairn/frontend/phase_math.h"
#include "cairn/graph/error.h"

namespace cairn::synthetic {
namespace {

void CheckCalibration(const ProjectorCalibration& calibration, const char* what) {
  std::string why;
  if (!calibration.IsValid(&why))
    throw InputError(std::string(what) + ": structured-light calibration: " + why);
  if (calibration.camera.HasDistortion())
    throw InputError(
        std::string(what) +
        ": structured-light calibration: camera.distortion: the renderer is distortion-free");
}

// Per camera pixel: lit by the projector (255), and where lit the projector column and the cosine
// of the incidence angle.
struct Illumination {
  cv::Mat lit;      // CV_8UC1
  cv::Mat u_p;      // CV_64FC1
  cv::Mat cos_inc;  // CV_64FC1
};

// The projector's view is used only as a shadow map: depth, no shading.
RenderedView ProjectorDepthView(const Scene& scene, const ProjectorCalibration& calibration,
                                const Pose3& T_world_camera) {
  RenderOptions options;
  options.shade = false;
  options.range_and_ids = false;
  return RenderView(scene, calibration.projector, T_world_camera * calibration.T_camera_projector,
                    options);
}

Illumination Illuminate(const RenderedView& cam, const RenderedView& proj,
                        const ProjectorCalibration& cal) {
  const int W = cal.camera.width, H = cal.camera.height;
  Illumination out;
  out.lit = cv::Mat::zeros(H, W, CV_8UC1);
  out.u_p = cv::Mat::zeros(H, W, CV_64FC1);
  out.cos_inc = cv::Mat::zeros(H, W, CV_64FC1);
  const Pose3 T_projector_camera = cal.T_camera_projector.inverse();
  const Eigen::Matrix3d R = T_projector_camera.rotation_matrix();
  const Eigen::Vector3d& t = T_projector_camera.translation;
  const Eigen::Vector3d projector_centre = cal.T_camera_projector.translation;
  const PinholeCamera& pc = cal.projector;
  const PinholeCamera& cc = cal.camera;
  // The camera ray of pixel (u, v) is (x_u, y_v, 1); in the projector frame R (x_u, y_v, 1) =
  // x_u R.col(0) + (y_v R.col(1) + R.col(2)): the bracket is fixed per row, x_u per column.
  std::vector<double> ray_x(static_cast<std::size_t>(W));
  for (int u = 0; u < W; ++u) ray_x[u] = (u - cc.cx) / cc.fx;
  const Eigen::Vector3d r0 = R.col(0);
  const float* zbuf = proj.depth.ptr<float>(0);
  const std::size_t zbuf_stride = proj.depth.step1();
  const double u_max = pc.width - 0.5, v_max = pc.height - 0.5;
  for (int v = 0; v < H; ++v) {
    const double ray_y = (v - cc.cy) / cc.fy;
    const Eigen::Vector3d row_dir = ray_y * R.col(1) + R.col(2);
    const float* depth = cam.depth.ptr<float>(v);
    const cv::Vec3f* normal = cam.normal_camera.ptr<cv::Vec3f>(v);
    unsigned char* lit = out.lit.ptr<unsigned char>(v);
    double* up_row = out.u_p.ptr<double>(v);
    double* cos_row = out.cos_inc.ptr<double>(v);
    for (int u = 0; u < W; ++u) {
      const double z = depth[u];
      if (!(z > 0.0) || !std::isfinite(z)) continue;
      const double xn = ray_x[u];
      const Eigen::Vector3d P_projector = z * (xn * r0 + row_dir) + t;  // = R * P + t
      if (P_projector.z() <= 0.0) continue;
      const double inv_z = 1.0 / P_projector.z();
      const double up = pc.fx * P_projector.x() * inv_z + pc.cx;
      const double vp = pc.fy * P_projector.y() * inv_z + pc.cy;
      if (!(up >= -0.5 && up < u_max && vp >= -0.5 && vp < v_max)) continue;
      const Eigen::Vector3d to_projector = projector_centre - Eigen::Vector3d(xn * z, ray_y * z, z);
      const double cos_inc = (normal[u][0] * to_projector.x() + normal[u][1] * to_projector.y() +
                              normal[u][2] * to_projector.z()) /
                             to_projector.norm();
      if (!(cos_inc > 0.0)) continue;
      // Nearest projector pixel: up, vp >= -0.5 here, so rounding is truncation of x + 0.5.
      const int iu = std::min(static_cast<int>(up + 0.5), pc.width - 1);
      const int iv = std::min(static_cast<int>(vp + 0.5), pc.height - 1);
      const double zp =
          zbuf[static_cast<std::size_t>(iv) * zbuf_stride + static_cast<std::size_t>(iu)];
      if (zp > 0.0 && zp < P_projector.z() - ProjectorShadowTolerance(P_projector.z()))
        continue;  // shadowed
      lit[u] = 255;
      up_row[u] = up;
      cos_row[u] = cos_inc;
    }
  }
  return out;
}

// The k-th smallest value (0-based), exactly what std::nth_element finds, in a third of its time on
// a frame's 300 000 peaks: a histogram over [min, max] finds the bin holding rank k, and only that
// bin's values are selected from. Reorders *values.
double OrderStatistic(std::vector<double>* values, std::size_t k) {
  std::vector<double>& v = *values;
  const auto [lo_it, hi_it] = std::minmax_element(v.begin(), v.end());
  const double lo = *lo_it, hi = *hi_it;
  if (!(hi > lo)) return lo;  // all equal (or not comparable: leave it to the caller's test)
  constexpr int kBins = 4096;
  const double scale = kBins / (hi - lo);
  auto bin = [&](double x) { return std::min(kBins - 1, static_cast<int>((x - lo) * scale)); };
  std::vector<std::size_t> count(kBins, 0);
  for (double x : v) ++count[bin(x)];
  int b = 0;
  std::size_t below = 0;
  while (below + count[b] <= k) below += count[b++];
  // The bin is monotone in x, so rank k is the (k - below)-th smallest of bin b.
  std::vector<double> in_bin;
  in_bin.reserve(count[b]);
  for (double x : v)
    if (bin(x) == b) in_bin.push_back(x);
  const auto nth = in_bin.begin() + static_cast<std::ptrdiff_t>(k - below);
  std::nth_element(in_bin.begin(), nth, in_bin.end());
  return *nth;
}

// One fringe image row of one group: I_k = base + half (1 + cos(phi + (k - 2) 2 pi / 3)) + sigma n,
// where cos(phi -+ 2 pi / 3) = -cos(phi) / 2 +- sqrt(3) / 2 sin(phi) (weights wc, ws), so one
// sincos per pixel and group serves the three shifts. Clamped to [0, 255]; 8-bit output is rounded.
// The restrict qualifiers let the loop vectorise (an 8-bit output could otherwise alias the
// inputs).
template <typename Pixel>
CAIRN_NO_TRAPPING_MATH void FringeRow(int W, const double* __restrict base,
                                      const double* __restrict half,
                                      const double* __restrict cos_phi,
                                      const double* __restrict sin_phi,
                                      const double* __restrict noise, double sigma, double wc,
                                      double ws, Pixel* __restrict out) {
  for (int u = 0; u < W; ++u) {
    double value = base[u] + half[u] * (1.0 + wc * cos_phi[u] + ws * sin_phi[u]) + sigma * noise[u];
    value = value > 0.0 ? value
                        : 0.0;  // std::max and std::min, written out (see CAIRN_NO_TRAPPING_MATH)
    value = value < 255.0 ? value : 255.0;
    if constexpr (std::is_same_v<Pixel, unsigned char>)
      out[u] =
          static_cast<unsigned char>(static_cast<int>(value + 0.5));  // value >= 0: round half up
    else
      out[u] = static_cast<float>(value);
  }
}

// The three rows of one group (shifts -2 pi / 3, 0, +2 pi / 3).
template <typename Pixel>
void FringeGroupRows(int W, const double* base, const double* half, const double* cos_phi,
                     const double* sin_phi, const double* noise, double sigma,
                     Pixel* const out[3]) {
  constexpr double kHalfSqrt3 = 0.86602540378443864676;
  const double cos_weight[3] = {-0.5, 1.0, -0.5}, sin_weight[3] = {kHalfSqrt3, 0.0, -kHalfSqrt3};
  for (int k = 0; k < 3; ++k)
    FringeRow(W, base, half, cos_phi, sin_phi, noise + static_cast<std::ptrdiff_t>(k) * W, sigma,
              cos_weight[k], sin_weight[k], out[k]);
}

}  // namespace

cv::Mat ProjectorVisibility(const Scene& scene, const ProjectorCalibration& calibration,
                            const Pose3& T_world_camera) {
  CheckCalibration(calibration, "ProjectorVisibility");
  const auto cam = RenderView(scene, calibration.camera, T_world_camera);
  const auto proj = ProjectorDepthView(scene, calibration, T_world_camera);
  return Illuminate(cam, proj, calibration).lit;
}

SimulatedFrame SimulateStructuredLight(const Scene& scene, const ProjectorCalibration& calibration,
                                       const Pose3& T_world_camera,
                                       const StructuredLightNoise& noise, std::uint64_t seed,
                                       cv::Mat* both_visible, const DecodeOptions& decode) {
  CheckCalibration(calibration, "SimulateStructuredLight");
  if (!(noise.grey_noise_std >= 0.0) || !std::isfinite(noise.grey_noise_std) ||
      !std::isfinite(noise.ambient) || !std::isfinite(noise.projector_gain) ||
      noise.ambient < 0.0 || noise.projector_gain < 0.0 ||
      !(noise.exposure_percentile >= 0.0 && noise.exposure_percentile <= 1.0) ||
      !(noise.exposure_target > 0.0 && noise.exposure_target <= 255.0))
    throw InputError(
        "SimulateStructuredLight: noise: grey_noise_std, ambient and projector_gain must be "
        "finite and non-negative, exposure_percentile in [0, 1], exposure_target in (0, 255]");
  const FringeDecoder decoder(calibration, decode);  // validates the options before the work
  const auto cam = RenderView(scene, calibration.camera, T_world_camera);
  const auto proj = ProjectorDepthView(scene, calibration, T_world_camera);
  const Illumination light = Illuminate(cam, proj, calibration);

  const int W = calibration.camera.width, H = calibration.camera.height;
  double exposure = 1.0;
  if (noise.auto_exposure) {
    std::vector<double> peaks;
    peaks.reserve(static_cast<std::size_t>(W) * H);
    for (int v = 0; v < H; ++v) {
      const cv::Vec3f* albedo = cam.albedo.ptr<cv::Vec3f>(v);
      const unsigned char* lit = light.lit.ptr<unsigned char>(v);
      const double* cosi = light.cos_inc.ptr<double>(v);
      for (int u = 0; u < W; ++u)
        if (lit[u]) {
          const double a = (albedo[u][0] + albedo[u][1] + albedo[u][2]) / 3.0;
          peaks.push_back(a * (noise.ambient + noise.projector_gain * cosi[u]));
        }
    }
    if (!peaks.empty()) {
      const double peak = OrderStatistic(
          &peaks, static_cast<std::size_t>(noise.exposure_percentile * (peaks.size() - 1)));
      if (peak > 0.0) exposure = std::clamp(noise.exposure_target / peak, 0.1, 10.0);
    }
  }
  const double ambient = noise.ambient * exposure, gain = noise.projector_gain * exposure;
  const std::size_t groups = calibration.periods.size();
  std::vector<cv::Mat> images(3 * groups);
  for (auto& m : images) m.create(H, W, noise.quantize_8bit ? CV_8UC1 : CV_32FC1);
  // Row by row: the per-pixel terms once, then per group one sincos per pixel and 3 W deviates.
  // Noise is drawn for every pixel, surface or not, so a pixel's noise does not depend on the
  // scene.
  NormalSampler gauss(seed);
  const double sigma = noise.grey_noise_std;
  const std::size_t w = static_cast<std::size_t>(W);
  std::vector<double> base(w), half(w), cos_phi(w), sin_phi(w), deviates(3 * w, 0.0);
  for (int v = 0; v < H; ++v) {
    const cv::Vec3f* albedo = cam.albedo.ptr<cv::Vec3f>(v);
    const float* depth = cam.depth.ptr<float>(v);
    const unsigned char* lit = light.lit.ptr<unsigned char>(v);
    const double* up = light.u_p.ptr<double>(v);
    const double* cosi = light.cos_inc.ptr<double>(v);
    for (int u = 0; u < W; ++u) {
      const bool surface = depth[u] > 0.0f;
      const double a = surface ? (albedo[u][0] + albedo[u][1] + albedo[u][2]) / 3.0 : 0.0;
      base[u] = ambient * a;
      half[u] = lit[u] ? 0.5 * gain * a * cosi[u] : 0.0;  // amplitude / 2
    }
    for (std::size_t g = 0; g < groups; ++g) {
      const double inv_period = 1.0 / calibration.periods[g];
      for (int u = 0; u < W; ++u)
        internal::SinCosTurns(up[u] * inv_period, &cos_phi[u], &sin_phi[u]);
      if (sigma > 0.0) gauss.Fill(deviates.data(), deviates.size());
      if (noise.quantize_8bit) {
        unsigned char* rows[3] = {images[3 * g].ptr<unsigned char>(v),
                                  images[3 * g + 1].ptr<unsigned char>(v),
                                  images[3 * g + 2].ptr<unsigned char>(v)};
        FringeGroupRows(W, base.data(), half.data(), cos_phi.data(), sin_phi.data(),
                        deviates.data(), sigma, rows);
      } else {
        float* rows[3] = {images[3 * g].ptr<float>(v), images[3 * g + 1].ptr<float>(v),
                          images[3 * g + 2].ptr<float>(v)};
        FringeGroupRows(W, base.data(), half.data(), cos_phi.data(), sin_phi.data(),
                        deviates.data(), sigma, rows);
      }
    }
  }

  const DecodedFringes decoded = decoder.Decode(images);
  SimulatedFrame out;
  Frame& frame = out.frame;
  frame.image = cam.color;
  frame.depth = decoded.depth;
  frame.valid = decoded.valid;
  frame.camera = calibration.camera;
  frame.fringe = std::move(images);
  frame.source = "synthetic structured light";
  out.truth.T_world_camera = T_world_camera;
  out.truth.depth = cam.depth;
  out.truth.object_ids = cam.object_ids;
  out.truth.face_ids = cam.face_ids;
  if (both_visible) *both_visible = light.lit;
  return out;
}

}  // namespace cairn::synthetic
