// Over 400 lines: phase, unwrapping and triangulation share the decoder state.
// Three-step phase decoding (seed 000 Eqs. 1-3), temporal phase unwrapping and camera-projector
// triangulation. See structured_light.h for the conventions and the choice of unwrapping.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "cairn/frontend/phase_math.h"
#include "cairn/frontend/structured_light.h"
#include "cairn/graph/error.h"
#include "structured_light_internal.h"

namespace cairn {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
const double kSqrt3 = std::sqrt(3.0);

cv::Mat ToFloat(const cv::Mat& image, const std::string& what) {
  if (image.empty()) throw InputError(what + ": empty image");
  if (image.channels() != 1)
    throw InputError(what + ": expected a single-channel grey image, got " +
                     std::to_string(image.channels()) + " channels");
  const int depth = image.depth();
  if (depth == CV_32F) return image;
  if (depth != CV_8U && depth != CV_16U && depth != CV_64F)
    throw InputError(what + ": unsupported pixel type (expected 8-bit, 16-bit or float)");
  cv::Mat out;
  image.convertTo(out, CV_32F);
  return out;
}

// Eqs. 1-3 for one pixel. Returns the wrapped phase in (-pi, pi].
inline double PhasePixel(double i1, double i2, double i3, double* texture, double* modulation) {
  const double s = kSqrt3 * (i1 - i3);  // 3 I'' sin(phi)
  const double c = 2.0 * i2 - i1 - i3;  // 3 I'' cos(phi)
  *texture = (i1 + i2 + i3) / 3.0;
  *modulation = std::sqrt(s * s + c * c) / 3.0;
  double phi = std::atan2(s, c);
  if (phi <= -kPi) phi = kPi;
  return phi;
}

}  // namespace

ThreeStepPhase ComputeThreeStepPhase(const cv::Mat& i1_in, const cv::Mat& i2_in,
                                     const cv::Mat& i3_in) {
  const cv::Mat i1 = ToFloat(i1_in, "fringe image 1"), i2 = ToFloat(i2_in, "fringe image 2"),
                i3 = ToFloat(i3_in, "fringe image 3");
  if (i1.size() != i2.size() || i1.size() != i3.size())
    throw InputError("fringe images: sizes differ within the group");
  ThreeStepPhase out;
  out.texture.create(i1.size(), CV_32FC1);
  out.modulation.create(i1.size(), CV_32FC1);
  out.wrapped_phase.create(i1.size(), CV_32FC1);
  for (int r = 0; r < i1.rows; ++r) {
    const float *a = i1.ptr<float>(r), *b = i2.ptr<float>(r), *c = i3.ptr<float>(r);
    float *t = out.texture.ptr<float>(r), *m = out.modulation.ptr<float>(r),
          *p = out.wrapped_phase.ptr<float>(r);
    for (int x = 0; x < i1.cols; ++x) {
      double tex, mod;
      p[x] = static_cast<float>(PhasePixel(a[x], b[x], c[x], &tex, &mod));
      t[x] = static_cast<float>(tex);
      m[x] = static_cast<float>(mod);
    }
  }
  return out;
}

cv::Mat ProjectorFringePattern(const PinholeCamera& projector, double period, int k) {
  if (projector.width <= 0 || projector.height <= 0)
    throw InputError("projector: image size must be positive");
  if (!(period > 0.0) || !std::isfinite(period)) throw InputError("fringe period must be positive");
  if (k < 1 || k > 3) throw InputError("fringe image index must be 1, 2 or 3");
  cv::Mat row(1, projector.width, CV_32FC1);
  for (int u = 0; u < projector.width; ++u)
    row.at<float>(0, u) =
        static_cast<float>(0.5 + 0.5 * std::cos(kTwoPi * u / period + (k - 2) * kTwoPi / 3.0));
  cv::Mat out;
  cv::repeat(row, projector.height, 1, out);
  return out;
}

FringeDecoder::FringeDecoder(const ProjectorCalibration& calibration, const DecodeOptions& options)
    : calibration_(calibration), options_(options) {
  std::string why;
  if (!calibration_.IsValid(&why)) throw InputError("structured-light calibration: " + why);
  if (!(options_.min_depth > 0.0) || !(options_.max_depth > options_.min_depth) ||
      !std::isfinite(options_.max_depth))
    throw InputError("decode options: need 0 < min_depth < max_depth (finite)");
  if (!(options_.min_modulation >= 0.0) || !std::isfinite(options_.min_modulation))
    throw InputError("decode options: min_modulation must be a finite non-negative number");
  if (std::isnan(options_.saturation_level))
    throw InputError("decode options: saturation_level must not be NaN");
  if (options_.min_neighbour_support < 0 || options_.min_neighbour_support > 8)
    throw InputError("decode options: min_neighbour_support must be 0..8");
  if (!(options_.max_unwrap_residual > 0.0))
    throw InputError("decode options: max_unwrap_residual must be positive");

  const PinholeCamera& cam = calibration_.camera;
  R_ = calibration_.T_camera_projector.rotation_matrix();
  const Eigen::Vector3d& t = calibration_.T_camera_projector.translation;
  a_ = R_.col(0).dot(t);
  b_ = R_.col(2).dot(t);
  ray_x_.create(cam.height, cam.width, CV_64FC1);
  ray_y_.create(cam.height, cam.width, CV_64FC1);
  if (!cam.HasDistortion()) {
    for (int v = 0; v < cam.height; ++v) {
      double* rx = ray_x_.ptr<double>(v);
      double* ry = ray_y_.ptr<double>(v);
      for (int u = 0; u < cam.width; ++u) {
        rx[u] = (u - cam.cx) / cam.fx;
        ry[u] = (v - cam.cy) / cam.fy;
      }
    }
  } else {
    std::vector<cv::Point2d> pixels, normalised;
    pixels.reserve(static_cast<std::size_t>(cam.width) * cam.height);
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) pixels.emplace_back(u, v);
    const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
    const std::vector<double> d(cam.distortion.begin(), cam.distortion.end());
    cv::undistortPoints(pixels, normalised, K, d);
    std::size_t i = 0;
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u, ++i) {
        ray_x_.at<double>(v, u) = normalised[i].x;
        ray_y_.at<double>(v, u) = normalised[i].y;
      }
  }
}

double FringeDecoder::TriangulateColumn(double u, double v, double u_p) const {
  const PinholeCamera& cam = calibration_.camera;
  Eigen::Vector3d r((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
  const int iu = static_cast<int>(u), iv = static_cast<int>(v);
  if (iu == u && iv == v && iu >= 0 && iv >= 0 && iu < cam.width && iv < cam.height) {
    r = Eigen::Vector3d(ray_x_.at<double>(iv, iu), ray_y_.at<double>(iv, iu), 1.0);
  } else if (cam.HasDistortion()) {
    std::vector<cv::Point2d> in{{u, v}}, out;
    const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
    const std::vector<double> d(cam.distortion.begin(), cam.distortion.end());
    cv::undistortPoints(in, out, K, d);
    r = Eigen::Vector3d(out[0].x, out[0].y, 1.0);
  }
  const double a = (u_p - calibration_.projector.cx) / calibration_.projector.fx;
  const double den = R_.col(0).dot(r) - a * R_.col(2).dot(r);
  if (std::abs(den) < 1e-12) return 0.0;
  const double z = (a_ - a * b_) / den;
  return z > 0.0 ? z : 0.0;
}

namespace {

// Everything the per-pixel decoding needs, fixed for a frame.
struct DecodeConstants {
  int width = 0, groups = 0;
  bool temporal = true;
  double sat = 0, min_mod_sq = 0, max_res = 0, zmin = 0, zmax = 0;
  double cut = 0;             // wrap point of the coarsest (absolute) phase
  std::vector<double> ratio;  // periods[g - 1] / periods[g]
  double fine_to_column = 0;  // periods.back() / 2 pi
  double proj_w = 0, proj_h = 0, cxp = 0, fxp = 0, cyp = 0, fyp = 0;
  Eigen::Vector3d c0, c1, c2, t;  // columns of R_camera_projector, projector centre
  double a = 0, b = 0;            // c0 . t, c2 . t
};

// Per-row scratch of DecodeRow.
struct RowScratch {
  std::vector<float> s, c, brightest, phi, m2;
  std::vector<std::int32_t> group_ok,
      good;  // 32-bit like the floats: loops mixing widths don't vectorise
  std::vector<double> abs_phase;
  explicit RowScratch(int width) {
    const std::size_t w = static_cast<std::size_t>(width);
    s.resize(w), c.resize(w), brightest.resize(w), phi.resize(w), m2.resize(w), group_ok.resize(w),
        good.resize(w);
    abs_phase.resize(w);
  }
};

// Per pixel of a row of one group: 3 I'' sin(phi), 3 I'' cos(phi) and the brightest of the three
// images. The restrict qualifiers let the loop vectorise: without them the compiler must assume
// that the float stores may change the 8-bit inputs.
template <typename Pixel>
void GroupTerms(const Pixel* __restrict r1, const Pixel* __restrict r2, const Pixel* __restrict r3,
                int W, float* __restrict s, float* __restrict c, float* __restrict brightest) {
  constexpr float kSqrt3f = 1.7320508075688772935f;
  for (int u = 0; u < W; ++u) {
    const float i1 = r1[u], i2 = r2[u], i3 = r3[u];
    brightest[u] = std::max(i1, std::max(i2, i3));
    s[u] = kSqrt3f * (i1 - i3);
    c[u] = 2.0f * i2 - i1 - i3;
  }
}

// One image row: phases of every group, temporal unwrapping, triangulation. `rows` holds the row of
// each of the 3 G images. Group by group over the row in simple loops, so that the pixels are
// independent in each (pixel by pixel, the unwrapping chain through the groups was the critical
// path) and the phase loops vectorise: the wrapped phases are computed in single precision (2e-7
// rad, the images themselves are 8-bit or float), the absolute phase is accumulated in double. The
// validity tests are and-ed into one flag; the modulation test compares squares.
template <typename Pixel>
void DecodeRow(const DecodeConstants& k, const Pixel* const* rows, const double* rx,
               const double* ry, float* tex, float* mod, float* wr, float* un, float* dep,
               unsigned char* ok, unsigned char* candidate, RowScratch* scratch) {
  using internal::FastAtan2f;
  using internal::RoundToInt;
  constexpr double kInvTwoPi = 1.0 / kTwoPi;
  constexpr float kPif = 3.14159265358979323846f;
  const int W = k.width;
  float* s = scratch->s.data();
  float* c = scratch->c.data();
  float* brightest = scratch->brightest.data();
  float* phi = scratch->phi.data();
  float* m2 = scratch->m2.data();
  std::int32_t* group_ok = scratch->group_ok.data();
  std::int32_t* good = scratch->good.data();
  double* abs_phase = scratch->abs_phase.data();
  const float sat = static_cast<float>(std::min(k.sat, 1e30));
  const float min_mod_sq = static_cast<float>(k.min_mod_sq);
  for (int g = 0; g < k.groups; ++g) {
    const Pixel* r1 = rows[3 * g];
    const Pixel* r2 = rows[3 * g + 1];
    const Pixel* r3 = rows[3 * g + 2];
    GroupTerms(r1, r2, r3, W, s, c, brightest);
    for (int u = 0; u < W; ++u) {
      m2[u] = s[u] * s[u] + c[u] * c[u];  // (3 I'')^2
      const float p = FastAtan2f(s[u], c[u]);
      phi[u] = p <= -kPif ? kPif : p;                              // (-pi, pi]
      group_ok[u] = (brightest[u] < sat) & (m2[u] >= min_mod_sq);  // not saturated, modulated
    }
    if (g == 0) {
      for (int u = 0; u < W; ++u) {
        double phase = phi[u];
        if (k.temporal) {
          // The coarsest phase is absolute: shift it into the window [cut, cut + 2 pi).
          double w = phase - k.cut;
          w += w < 0.0 ? kTwoPi : 0.0;
          w -= w >= kTwoPi ? kTwoPi : 0.0;
          phase = k.cut + w;
        }
        abs_phase[u] = phase;
        good[u] = group_ok[u];
      }
    } else {
      const double ratio = k.ratio[g];
      for (int u = 0; u < W; ++u) {
        const double predicted = abs_phase[u] * ratio, p = phi[u];
        const double phase = p + kTwoPi * RoundToInt((predicted - p) * kInvTwoPi);
        abs_phase[u] = phase;
        good[u] &= group_ok[u] & !(std::abs(predicted - phase) > k.max_res);
      }
    }
  }
  // I' and I'' of the finest group.
  const int last = 3 * (k.groups - 1);
  for (int u = 0; u < W; ++u) {
    tex[u] = (static_cast<float>(rows[last][u]) + static_cast<float>(rows[last + 1][u]) +
              static_cast<float>(rows[last + 2][u])) /
             3.0f;
    mod[u] = std::sqrt(m2[u]) / 3.0f;
    wr[u] = phi[u];
    un[u] = static_cast<float>(abs_phase[u]);
  }
  for (int u = 0; u < W; ++u) {
    if (!good[u]) continue;
    if (!k.temporal) {
      candidate[u] = 255;
      continue;
    }
    const double u_p = abs_phase[u] * k.fine_to_column;
    if (u_p < -0.5 || u_p > k.proj_w - 0.5) continue;
    const double a = (u_p - k.cxp) / k.fxp;
    const double cr = k.c0.x() * rx[u] + k.c0.y() * ry[u] + k.c0.z();
    const double dr = k.c2.x() * rx[u] + k.c2.y() * ry[u] + k.c2.z();
    const double den = cr - a * dr;
    if (std::abs(den) < 1e-12) continue;
    const double z = (k.a - a * k.b) / den;
    if (!(z >= k.zmin && z <= k.zmax)) continue;
    // The point must lie in front of the projector and inside its image vertically.
    const Eigen::Vector3d d(rx[u] * z - k.t.x(), ry[u] * z - k.t.y(), z - k.t.z());
    const double zp = k.c2.dot(d);
    if (zp <= 0.0) continue;
    const double v_p = k.fyp * k.c1.dot(d) / zp + k.cyp;
    if (v_p < -0.5 || v_p > k.proj_h - 0.5) continue;
    dep[u] = static_cast<float>(z);
    ok[u] = 255;
  }
}

}  // namespace

DecodedFringes FringeDecoder::Decode(const std::vector<cv::Mat>& images) const {
  const ProjectorCalibration& cal = calibration_;
  const std::size_t groups = cal.periods.size();
  if (images.size() != 3 * groups)
    throw InputError("fringe images: expected " + std::to_string(3 * groups) + " (3 per period, " +
                     std::to_string(groups) + " periods), got " + std::to_string(images.size()));
  const int W = cal.camera.width, H = cal.camera.height;
  // 8-bit images (the simulation's and the usual camera's) are read as they are; anything else is
  // converted to float first.
  bool all_8bit = true;
  for (const cv::Mat& m : images) all_8bit = all_8bit && m.type() == CV_8UC1;
  std::vector<cv::Mat> f(images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    f[i] = all_8bit ? images[i] : ToFloat(images[i], "fringe image " + std::to_string(i));
    if (f[i].cols != W || f[i].rows != H)
      throw InputError("fringe image " + std::to_string(i) + ": size " + std::to_string(f[i].cols) +
                       "x" + std::to_string(f[i].rows) + " does not match the calibrated camera " +
                       std::to_string(W) + "x" + std::to_string(H));
  }

  DecodedFringes out;
  out.texture.create(H, W, CV_32FC1);
  out.modulation.create(H, W, CV_32FC1);
  out.wrapped_phase.create(H, W, CV_32FC1);
  out.unwrapped_phase.create(H, W, CV_32FC1);
  out.depth = cv::Mat::zeros(H, W, CV_32FC1);
  out.valid = cv::Mat::zeros(H, W, CV_8UC1);

  DecodeConstants k;
  k.width = W;
  k.groups = static_cast<int>(groups);
  k.proj_w = cal.projector.width;
  k.proj_h = cal.projector.height;
  const double p0 = cal.periods[0];
  k.temporal = groups > 1 || p0 >= k.proj_w;
  // The coarsest phase is absolute: columns -0.5 .. W-0.5 map to phases [lo0, hi0] inside one
  // 2 pi window; the wrap point goes to the middle of the unused guard band.
  const double lo0 = kTwoPi * (-0.5) / p0, hi0 = kTwoPi * (k.proj_w - 0.5) / p0;
  k.cut = lo0 - 0.5 * (kTwoPi - (hi0 - lo0));
  k.ratio.assign(groups, 1.0);
  for (std::size_t g = 1; g < groups; ++g) k.ratio[g] = cal.periods[g - 1] / cal.periods[g];
  k.fine_to_column = cal.periods.back() / kTwoPi;
  k.cxp = cal.projector.cx;
  k.fxp = cal.projector.fx;
  k.cyp = cal.projector.cy;
  k.fyp = cal.projector.fy;
  k.c0 = R_.col(0);
  k.c1 = R_.col(1);
  k.c2 = R_.col(2);
  k.t = cal.T_camera_projector.translation;
  k.a = a_;
  k.b = b_;
  k.sat = options_.saturation_level;
  k.min_mod_sq = 9.0 * options_.min_modulation * options_.min_modulation;
  k.max_res = options_.max_unwrap_residual;
  k.zmin = options_.min_depth;
  k.zmax = options_.max_depth;

  cv::Mat fine_candidate;  // spatial fallback: pixels passing the photometric tests
  if (!k.temporal) fine_candidate = cv::Mat::zeros(H, W, CV_8UC1);

  RowScratch scratch(W);
  std::vector<const unsigned char*> rows8(f.size());
  std::vector<const float*> rows32(f.size());
  for (int v = 0; v < H; ++v) {
    float* tex = out.texture.ptr<float>(v);
    float* mod = out.modulation.ptr<float>(v);
    float* wr = out.wrapped_phase.ptr<float>(v);
    float* un = out.unwrapped_phase.ptr<float>(v);
    float* dep = out.depth.ptr<float>(v);
    unsigned char* ok = out.valid.ptr<unsigned char>(v);
    unsigned char* candidate = k.temporal ? nullptr : fine_candidate.ptr<unsigned char>(v);
    const double* rx = ray_x_.ptr<double>(v);
    const double* ry = ray_y_.ptr<double>(v);
    if (all_8bit) {
      for (std::size_t i = 0; i < f.size(); ++i) rows8[i] = f[i].ptr<unsigned char>(v);
      DecodeRow(k, rows8.data(), rx, ry, tex, mod, wr, un, dep, ok, candidate, &scratch);
    } else {
      for (std::size_t i = 0; i < f.size(); ++i) rows32[i] = f[i].ptr<float>(v);
      DecodeRow(k, rows32.data(), rx, ry, tex, mod, wr, un, dep, ok, candidate, &scratch);
    }
  }

  if (!k.temporal) {
    internal::SpatialUnwrapAndTriangulate(*this, fine_candidate, &out);
  }
  if (options_.min_neighbour_support > 0) {
    // Support of each valid pixel: its valid 8-neighbours within half a fine period (in fine
    // phase). One pass per neighbour offset over the row: simple loops that vectorise, instead of
    // a 3x3 window per pixel.
    const float tol = static_cast<float>(0.5 * kTwoPi);
    cv::Mat keep = out.valid.clone();
    std::vector<std::int32_t> support(static_cast<std::size_t>(W));
    std::vector<float> neighbour_ok(static_cast<std::size_t>(W));
    for (int v = 0; v < H; ++v) {
      const unsigned char* ok = out.valid.ptr<unsigned char>(v);
      const float* ph = out.unwrapped_phase.ptr<float>(v);
      std::fill(support.begin(), support.end(), 0);
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = v + dy;
        if (y < 0 || y >= H) continue;
        const unsigned char* ok_n = out.valid.ptr<unsigned char>(y);
        const float* ph_n = out.unwrapped_phase.ptr<float>(y);
        for (int u = 0; u < W; ++u) neighbour_ok[u] = ok_n[u] ? 1.0f : 0.0f;
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int u0 = std::max(0, -dx), u1 = std::min(W, W - dx);
          for (int u = u0; u < u1; ++u)
            support[u] += (neighbour_ok[u + dx] > 0.0f) & (std::abs(ph_n[u + dx] - ph[u]) <= tol);
        }
      }
      unsigned char* keep_row = keep.ptr<unsigned char>(v);
      float* dep = out.depth.ptr<float>(v);
      for (int u = 0; u < W; ++u) {
        if (ok[u] && support[u] < options_.min_neighbour_support) {
          keep_row[u] = 0;
          dep[u] = 0.0f;
        }
      }
    }
    out.valid = keep;
  }
  return out;
}

DecodedFringes DecodeFringes(const std::vector<cv::Mat>& images,
                             const ProjectorCalibration& calibration,
                             const DecodeOptions& options) {
  return FringeDecoder(calibration, options).Decode(images);
}

namespace internal {

bool DepthFromAbsolutePhase(const FringeDecoder& decoder, int u, int v, double abs_phase,
                            double* depth) {
  const ProjectorCalibration& cal = decoder.calibration();
  const double u_p = abs_phase * cal.periods.back() / kTwoPi;
  if (u_p < -0.5 || u_p > cal.projector.width - 0.5) return false;
  const double z = decoder.TriangulateColumn(u, v, u_p);
  if (!(z >= decoder.options().min_depth && z <= decoder.options().max_depth)) return false;
  *depth = z;
  return true;
}

}  // namespace internal
}  // namespace cairn
