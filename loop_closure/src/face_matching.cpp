#include "cairn/loop_closure/face_matching.h"

#include <algorithm>
#include <cmath>

namespace cairn {

namespace {
constexpr double kPi = 3.14159265358979323846;

bool Truncated(const LandmarkFace& f, double fraction) { return f.border_fraction > fraction; }

bool WithinRatio(double a, double b, double ratio) {
  if (!(a > 0.0) || !(b > 0.0)) return false;
  return std::max(a / b, b / a) <= ratio;
}
}  // namespace

FaceMatch CompareFaces(const LandmarkFace& a, const LandmarkFace& b,
                       const FaceMatchOptions& options) {
  FaceMatch m;
  m.colour = ColourDisparity(a.mean_rgb, b.mean_rgb, options.colour_metric);
  const ShapeAlignment shape = CompareShapes(a.shape, b.shape);
  m.shape = shape.disparity;
  m.rotation_rad = shape.rotation_rad;
  m.combined = options.colour_weight * m.colour + (1.0 - options.colour_weight) * m.shape;
  m.extent_ok = Truncated(a, options.truncated_border_fraction) ||
                Truncated(b, options.truncated_border_fraction) ||
                (WithinRatio(a.extent_m.x(), b.extent_m.x(), options.max_extent_ratio) &&
                 WithinRatio(a.extent_m.y(), b.extent_m.y(), options.max_extent_ratio));
  m.accepted = m.colour <= options.max_colour_disparity && m.shape <= options.max_shape_disparity &&
               m.extent_ok;
  return m;
}

std::array<float, kFaceSignatureSize> FaceSignature(const LandmarkFace& face) {
  std::array<float, kFaceSignatureSize> s{};
  for (int k = 0; k < 3; ++k)
    s[static_cast<std::size_t>(k)] = static_cast<float>(face.mean_lab[k] / 20.0);
  const double log_ratio = std::log(1.6);
  s[3] = static_cast<float>(std::log(std::max(face.extent_m.x(), 1e-3)) / log_ratio);
  s[4] = static_cast<float>(std::log(std::max(face.extent_m.y(), 1e-3)) / log_ratio);
  const std::vector<double>& h = face.shape.bins;
  double total = 0.0;
  for (double x : h) total += x;
  const int n = static_cast<int>(h.size());
  for (int m = 1; m <= 4; ++m) {
    double re = 0.0, im = 0.0;
    for (int k = 0; k < n; ++k) {
      const double angle = 2.0 * kPi * m * k / n;
      re += h[static_cast<std::size_t>(k)] * std::cos(angle);
      im -= h[static_cast<std::size_t>(k)] * std::sin(angle);
    }
    const double magnitude = total > 0.0 ? std::hypot(re, im) / total : 0.0;
    s[static_cast<std::size_t>(4 + m)] = static_cast<float>(magnitude / 0.25);
  }
  return s;
}

}  // namespace cairn
