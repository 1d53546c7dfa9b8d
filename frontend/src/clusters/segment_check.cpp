#include "segment_check.h"

#include <algorithm>
#include <cmath>

namespace cairn::clusters {
namespace {

constexpr float kPi = 3.14159265358979F;

bool Inside(const cv::Mat& image, int u, int v) {
  return u >= 0 && v >= 0 && u < image.cols && v < image.rows;
}

bool IsEdge(const cv::Mat& edges, int u, int v) {
  return Inside(edges, u, v) && edges.at<unsigned char>(v, u) != 0;
}

bool ValidAt(const DepthView& view, int u, int v) {
  if (!Inside(view.depth, u, v)) return false;
  const float z = view.depth.at<float>(v, u);
  if (!(z > 0.0F) || !std::isfinite(z)) return false;
  return view.valid.empty() || view.valid.at<unsigned char>(v, u) != 0;
}

cv::Point RoundPixel(const Eigen::Vector2f& p) {
  return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
}

// Does a segment with unit direction `direction` cross the edge at pixel (u, v)? Without normals
// every edge pixel is crossed; with them, only when the segment runs within the crossing angle of
// the edge's normal (|cos| of the angle to the normal >= min_cos).
bool CrossesEdgeAt(const DepthView& view, int u, int v, const Eigen::Vector2f& direction,
                   float min_cos) {
  if (!IsEdge(view.edges, u, v)) return false;
  if (view.edge_normals.empty()) return true;
  const cv::Vec2f n = view.edge_normals.at<cv::Vec2f>(v, u);
  return std::abs(n[0] * direction.x() + n[1] * direction.y()) >= min_cos;
}

// An 8-connected path can pass between the two pixels of a diagonal edge line without landing on
// either; a diagonal step whose two side pixels are both (crossed) edge pixels crosses the line.
bool DiagonalStepCrossesEdge(const DepthView& view, const cv::Point& from, const cv::Point& to,
                             const Eigen::Vector2f& direction, float min_cos) {
  if (std::abs(to.x - from.x) != 1 || std::abs(to.y - from.y) != 1) return false;
  return CrossesEdgeAt(view, to.x, from.y, direction, min_cos) &&
         CrossesEdgeAt(view, from.x, to.y, direction, min_cos);
}

// Eq. 6's threshold and the step threshold: an absolute part plus a part growing with depth (the
// noise of every depth sensor grows with distance).
float Tolerance(float absolute_m, float relative, float z) { return absolute_m + relative * z; }

}  // namespace

const char* ToString(SegmentVerdict verdict) {
  switch (verdict) {
    case SegmentVerdict::kContinuous:
      return "continuous";
    case SegmentVerdict::kCrossesEdge:
      return "crosses a depth edge";
    case SegmentVerdict::kOutsideDepthBand:
      return "outside the depth band (Eq. 6)";
    case SegmentVerdict::kDepthStep:
      return "depth step";
    case SegmentVerdict::kRoughPath:
      return "rough path (RMS deviation)";
    case SegmentVerdict::kMissingDepth:
      return "missing depth";
    case SegmentVerdict::kOutsideImage:
      return "outside the image";
  }
  return "unknown";
}

float DepthUnder(const DepthView& view, const Eigen::Vector2f& pixel, Eigen::Vector2f* source) {
  const cv::Point p = RoundPixel(pixel);
  if (!Inside(view.depth, p.x, p.y)) return 0.0F;
  cv::Point from = p;
  float nearest = 0.0F;
  if (ValidAt(view, p.x, p.y)) {
    nearest = view.depth.at<float>(p.y, p.x);
  } else {
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) {
        if (!ValidAt(view, p.x + du, p.y + dv)) continue;
        const float z = view.depth.at<float>(p.y + dv, p.x + du);
        if (nearest == 0.0F || z < nearest) {
          nearest = z;
          from = cv::Point(p.x + du, p.y + dv);
        }
      }
  }
  if (source != nullptr)
    *source = Eigen::Vector2f(static_cast<float>(from.x), static_cast<float>(from.y));
  return nearest;
}

SegmentCheck CheckSegment(const DepthView& view, const Eigen::Vector2f& a, float z_a,
                          const Eigen::Vector2f& b, float z_b, const SegmentTestOptions& options,
                          MarginAtB margin_at_b) {
  SegmentCheck result;
  const cv::Point pa = RoundPixel(a), pb = RoundPixel(b);
  if (!Inside(view.depth, pa.x, pa.y) || !Inside(view.depth, pb.x, pb.y)) {
    result.verdict = SegmentVerdict::kOutsideImage;
    return result;
  }
  // Eqs. 4 and 5: the end points' depth range, widened by Eq. 6's threshold.
  const float z_min = std::min(z_a, z_b), z_max = std::max(z_a, z_b);
  const float band = Tolerance(options.depth_threshold_m, options.depth_threshold_relative, z_max);
  const bool step_test = options.step_threshold_m > 0.0F || options.step_threshold_relative > 0.0F;
  const float min_cos = std::cos(options.crossing_angle_deg * kPi / 180.0F);

  const float length = (b - a).norm();
  const Eigen::Vector2f direction =
      length > 0.0F ? Eigen::Vector2f((b - a) / length) : Eigen::Vector2f::Zero();
  const float spacing = std::max(options.sample_spacing_px, 1e-3F);
  const int steps = std::max(1, static_cast<int>(std::ceil(length / spacing)));
  int missing = 0;
  int band_run = 0, step_run = 0;  // consecutive samples violating Eq. 6 / the step threshold
  const int min_run = std::max(1, options.min_violation_run);
  double deviation_sum = 0.0, deviation_squares = 0.0;
  cv::Point previous = pa;
  for (int k = 1; k < steps; ++k) {
    const float t = static_cast<float>(k) / static_cast<float>(steps);
    const cv::Point p = RoundPixel(a + t * (b - a));
    if (p == previous || p == pb) continue;  // short steps revisit pixels
    const bool near_end =
        t * length < options.endpoint_margin_px ||
        (margin_at_b == MarginAtB::kYes && (1.0F - t) * length < options.endpoint_margin_px);
    if (!near_end && !view.edges.empty() &&
        (CrossesEdgeAt(view, p.x, p.y, direction, min_cos) ||
         DiagonalStepCrossesEdge(view, previous, p, direction, min_cos))) {
      result.verdict = SegmentVerdict::kCrossesEdge;
      return result;
    }
    previous = p;
    if (!ValidAt(view, p.x, p.y)) {
      if (!near_end) {
        ++missing;
        ++result.samples;
      }
      band_run = step_run = 0;
      continue;
    }
    ++result.samples;
    const float z = view.depth.at<float>(p.y, p.x);
    // Eq. 6: Minimum_depth_value - threshold < samplepoint depth < Maximum_depth_value + threshold.
    band_run = (z > z_min - band && z < z_max + band) ? 0 : band_run + 1;
    if (band_run >= min_run) {
      result.verdict = SegmentVerdict::kOutsideDepthBand;
      return result;
    }
    // Linear in inverse depth: exact on planar surfaces.
    const float z_interpolated = 1.0F / ((1.0F - t) / z_a + t / z_b);
    const float deviation = std::abs(z - z_interpolated);
    deviation_sum += deviation;
    deviation_squares += static_cast<double>(deviation) * deviation;
    const bool steps_away =
        step_test && deviation > Tolerance(options.step_threshold_m,
                                           options.step_threshold_relative, z_interpolated);
    step_run = steps_away ? step_run + 1 : 0;
    if (step_run >= min_run) {
      result.verdict = SegmentVerdict::kDepthStep;
      return result;
    }
  }
  // Neighbouring pixels leave nothing to sample: their own depths must agree.
  if (result.samples == 0 && z_max - z_min > band) {
    result.verdict = SegmentVerdict::kOutsideDepthBand;
    return result;
  }
  if (static_cast<float>(missing) >
      options.max_missing_fraction * static_cast<float>(result.samples)) {
    result.verdict = SegmentVerdict::kMissingDepth;
    return result;
  }
  const int with_depth = result.samples - missing;
  if (with_depth > 0) {
    result.mean_deviation_m = static_cast<float>(deviation_sum / with_depth);
    result.rms_deviation_m = static_cast<float>(std::sqrt(deviation_squares / with_depth));
  }
  const float rms_limit = Tolerance(options.rms_threshold_m, options.rms_threshold_relative, z_max);
  if (rms_limit > 0.0F && result.rms_deviation_m > rms_limit)
    result.verdict = SegmentVerdict::kRoughPath;
  return result;
}

}  // namespace cairn::clusters
