#pragma once
// Internal to the landmark clustering, exposed for its tests: step 2 of seed 000 Sect. 3.2.1, the
// Canny-Deriche edges of the depth image (the depth discontinuities that bound objects).
#include <opencv2/core.hpp>

namespace cairn::clusters {

struct DepthEdgeOptions {
  // Deriche's recursive derivative filter (cv::ximgproc::GradientDericheX/Y): alpha (1/px) sets the
  // width, larger = less smoothing and sharper localisation; omega (small, > 0) tends to Deriche's
  // original x exp(-alpha |x|) filter as it goes to 0.
  double alpha = 1.0;
  double omega = 0.01;
  // Hysteresis thresholds of the gradient magnitude, written as the height (metres) of the depth
  // step that gives this response: edges start at high_step_m and continue down to low_step_m.
  float low_step_m = 0.02F;
  float high_step_m = 0.04F;
};

struct DepthEdgeMap {
  cv::Mat edges;    // CV_8UC1, 255 on depth edges
  cv::Mat normals;  // CV_32FC2, the unit gradient direction at edge pixels ((0, 0) elsewhere)
};

/// The depth edges and their normals: Deriche gradients of the depth (invalid pixels read as 0 m,
/// so the rim of a hole is an edge too: what lies behind a hole is unknown), then Canny's
/// non-maximum suppression and hysteresis (cv::Canny on the given gradients). `depth` CV_32FC1
/// metres, `valid` CV_8UC1 or empty (= finite positive depth).
DepthEdgeMap DepthEdges(const cv::Mat& depth, const cv::Mat& valid,
                        const DepthEdgeOptions& options);

}  // namespace cairn::clusters
