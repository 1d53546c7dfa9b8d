#include "depth_edges.h"

#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

namespace cairn::clusters {
namespace {

// The signed peak response of the Deriche derivative to a unit step (rising in +x, or +y when
// `vertical`). Dividing by it makes the gradient read "metres of depth step" and undoes any sign
// convention of the filter, so that Canny's non-maximum suppression sees the true direction.
double UnitStepPeak(double alpha, double omega, bool vertical) {
  // Long enough for the filter's response to decay before the far border (zero history there).
  const int kLong = 64 + 16 * static_cast<int>(std::ceil(8.0 / alpha));
  constexpr int kShort = 16;
  cv::Mat step(vertical ? kLong : kShort, vertical ? kShort : kLong, CV_32FC1, cv::Scalar(0));
  if (vertical)
    step.rowRange(kLong / 2, kLong).setTo(1.0F);
  else
    step.colRange(kLong / 2, kLong).setTo(1.0F);
  cv::Mat response;
  if (vertical)
    cv::ximgproc::GradientDericheY(step, response, alpha, omega);
  else
    cv::ximgproc::GradientDericheX(step, response, alpha, omega);
  const cv::Mat line = vertical ? response.col(kShort / 2) : response.row(kShort / 2);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(line, &lo, &hi);
  return std::abs(hi) >= std::abs(lo) ? hi : lo;
}

}  // namespace

DepthEdgeMap DepthEdges(const cv::Mat& depth, const cv::Mat& valid,
                        const DepthEdgeOptions& options) {
  cv::Mat input(depth.size(), CV_32FC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v) {
    const float* z = depth.ptr<float>(v);
    const unsigned char* ok = valid.empty() ? nullptr : valid.ptr<unsigned char>(v);
    float* out = input.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u)
      if (z[u] > 0.0F && std::isfinite(z[u]) && (ok == nullptr || ok[u] != 0)) out[u] = z[u];
  }
  // The recursive filters start from zero history, which makes the image border look like a step;
  // replicated padding (a few filter widths) keeps edges off the border.
  const int pad = static_cast<int>(std::ceil(8.0 / options.alpha)) + 2;
  cv::Mat padded;
  cv::copyMakeBorder(input, padded, pad, pad, pad, pad, cv::BORDER_REPLICATE);
  cv::Mat gx_padded, gy_padded;
  cv::ximgproc::GradientDericheX(padded, gx_padded, options.alpha, options.omega);
  cv::ximgproc::GradientDericheY(padded, gy_padded, options.alpha, options.omega);
  const cv::Rect inner(pad, pad, input.cols, input.rows);
  const cv::Mat gx = gx_padded(inner), gy = gy_padded(inner);
  // cv::Canny takes 16-bit gradients: one unit = 1 mm of equivalent depth step (saturating at 32
  // m).
  constexpr double kUnitsPerMetre = 1000.0;
  cv::Mat dx, dy;
  gx.convertTo(dx, CV_16S, kUnitsPerMetre / UnitStepPeak(options.alpha, options.omega, false));
  gy.convertTo(dy, CV_16S, kUnitsPerMetre / UnitStepPeak(options.alpha, options.omega, true));
  DepthEdgeMap map;
  cv::Canny(dx, dy, map.edges, options.low_step_m * kUnitsPerMetre,
            options.high_step_m * kUnitsPerMetre,
            /*L2gradient=*/true);
  map.normals = cv::Mat(depth.size(), CV_32FC2, cv::Scalar(0, 0));
  for (int v = 0; v < depth.rows; ++v) {
    const unsigned char* edge = map.edges.ptr<unsigned char>(v);
    const short* gu = dx.ptr<short>(v);
    const short* gv = dy.ptr<short>(v);
    cv::Vec2f* normal = map.normals.ptr<cv::Vec2f>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (edge[u] == 0) continue;
      const float x = gu[u], y = gv[u], norm = std::hypot(x, y);
      if (norm > 0.0F) normal[u] = cv::Vec2f(x / norm, y / norm);
    }
  }
  return map;
}

}  // namespace cairn::clusters
