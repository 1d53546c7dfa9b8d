#include "cairn/loop_closure/shape_signature.h"

#include <algorithm>
#include <cmath>

#include "cairn/graph/error.h"

namespace cairn {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double ShapeHistogram::BinWidthRad() const {
  return bins.empty() ? 0.0 : kPi / static_cast<double>(bins.size());
}

double ShapeHistogram::Energy() const {
  double e = 0.0;
  for (double b : bins) e += b * b;
  return e;
}

ShapeHistogram EdgeOrientationHistogram(const std::vector<Eigen::Vector2d>& polygon, int bins,
                                        const std::vector<bool>* include_edge) {
  if (bins < 4) throw InputError("shape histogram: at least 4 bins");
  if (include_edge && include_edge->size() != polygon.size())
    throw InputError("shape histogram: include_edge must have one entry per edge");
  ShapeHistogram h;
  h.bins.assign(static_cast<std::size_t>(bins), 0.0);
  const std::size_t n = polygon.size();
  if (n < 2) return h;
  const double width = kPi / bins;
  for (std::size_t i = 0; i < n; ++i) {
    if (include_edge && !(*include_edge)[i]) continue;
    const Eigen::Vector2d d = polygon[(i + 1) % n] - polygon[i];
    const double length = d.norm();
    if (!(length > 0.0)) continue;
    double angle = std::atan2(d.y(), d.x());  // (-pi, pi]
    if (angle < 0.0) angle += kPi;
    if (angle >= kPi) angle -= kPi;
    // Bin centres at (k + 0.5) * width: split between the two nearest centres.
    const double position = angle / width - 0.5;
    const double lower = std::floor(position);
    const double t = position - lower;
    const int k0 = (static_cast<int>(lower) % bins + bins) % bins;
    const int k1 = (k0 + 1) % bins;
    h.bins[static_cast<std::size_t>(k0)] += (1.0 - t) * length;
    h.bins[static_cast<std::size_t>(k1)] += t * length;
  }
  return h;
}

namespace {

// The histogram smoothed circularly with a Gaussian of sigma = 1 bin (over +-3 bins): an edge's
// orientation then moves its weight continuously between bins, and the comparison at fractional
// shifts interpolates a smooth curve.
std::vector<double> Smoothed(const std::vector<double>& bins) {
  const int n = static_cast<int>(bins.size());
  static constexpr double kWeights[] = {0.0044, 0.0540, 0.2420, 0.3992, 0.2420, 0.0540, 0.0044};
  std::vector<double> out(bins.size(), 0.0);
  for (int i = 0; i < n; ++i)
    for (int k = -3; k <= 3; ++k)
      out[static_cast<std::size_t>(i)] +=
          kWeights[k + 3] * bins[static_cast<std::size_t>(((i + k) % n + n) % n)];
  return out;
}

double Energy(const std::vector<double>& v) {
  double e = 0.0;
  for (double x : v) e += x * x;
  return e;
}

// ||a - b shifted by `shift` bins|| / sqrt(||a||^2 + ||b||^2), b linearly interpolated between
// whole-bin shifts; b's bin (i + shift) goes with a's bin i.
double DisparityAt(const std::vector<double>& a, const std::vector<double>& b, double shift) {
  const int n = static_cast<int>(a.size());
  const double whole = std::floor(shift), t = shift - whole;
  const int s0 = static_cast<int>(whole);
  double squared = 0.0;
  for (int i = 0; i < n; ++i) {
    const double b0 = b[static_cast<std::size_t>(((i + s0) % n + n) % n)];
    const double b1 = b[static_cast<std::size_t>(((i + s0 + 1) % n + n) % n)];
    const double d = a[static_cast<std::size_t>(i)] - ((1.0 - t) * b0 + t * b1);
    squared += d * d;
  }
  const double energy = Energy(a) + Energy(b);
  return energy > 0.0 ? std::min(1.0, std::sqrt(squared / energy)) : 1.0;
}

}  // namespace

ShapeAlignment CompareShapes(const ShapeHistogram& a, const ShapeHistogram& b) {
  if (a.bins.size() != b.bins.size() || a.bins.empty())
    throw InputError("shape comparison: the histograms need the same, non-zero size");
  const int n = static_cast<int>(a.bins.size());
  ShapeAlignment best;
  const std::vector<double> sa = Smoothed(a.bins), sb = Smoothed(b.bins);
  if (!(Energy(sa) > 0.0) || !(Energy(sb) > 0.0)) return best;
  std::vector<double> correlation(static_cast<std::size_t>(n), 0.0);
  for (int s = 0; s < n; ++s) {
    double c = 0.0;
    for (int i = 0; i < n; ++i)
      c += sa[static_cast<std::size_t>(i)] * sb[static_cast<std::size_t>((i + s) % n)];
    correlation[static_cast<std::size_t>(s)] = c;
  }
  // The largest correlation; ties go to the smallest |shift| so that the result does not depend
  // on the argument order.
  auto signed_shift = [n](int s) { return s > n / 2 ? s - n : s; };
  int shift = 0;
  for (int s = 1; s < n; ++s) {
    const double c = correlation[static_cast<std::size_t>(s)];
    const double c_best = correlation[static_cast<std::size_t>(shift)];
    if (c > c_best || (c == c_best && std::abs(signed_shift(s)) < std::abs(signed_shift(shift))))
      shift = s;
  }
  const double left = correlation[static_cast<std::size_t>((shift + n - 1) % n)];
  const double centre = correlation[static_cast<std::size_t>(shift)];
  const double right = correlation[static_cast<std::size_t>((shift + 1) % n)];
  const double curvature = left - 2.0 * centre + right;
  double offset = 0.0;
  if (curvature < 0.0) offset = std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5);
  const double fractional = signed_shift(shift) + offset;
  best.shift_bins = shift;
  // The mean of both directions, so that Compare(a, b) and Compare(b, a) agree exactly.
  best.disparity = 0.5 * (DisparityAt(sa, sb, fractional) + DisparityAt(sb, sa, -fractional));
  // b's bin i + shift matches a's bin i: b is a turned by the shift.
  double rotation = fractional * a.BinWidthRad();
  if (rotation <= -kPi / 2) rotation += kPi;
  if (rotation > kPi / 2) rotation -= kPi;
  best.rotation_rad = rotation;
  return best;
}

}  // namespace cairn
