#pragma once
// Internal to the landmark clustering (depth_clusters.cpp), exposed for its tests: the depth test
// along the segment between two keypoints (seed 000 Sect. 3.2.1 step 4, Eqs. 4-7) and the depth
// lookup under a keypoint.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cairn/frontend/depth_clusters.h"

namespace cairn::clusters {

/// The images a segment is checked against, all of the frame's size.
struct DepthView {
  cv::Mat depth;  // CV_32FC1 metres
  cv::Mat valid;  // CV_8UC1, non-zero where the depth is trusted (finite and positive)
  cv::Mat edges;  // CV_8UC1, non-zero on depth discontinuities (Canny-Deriche); empty = none
  // CV_32FC2, the unit depth-gradient direction (the edge's normal) at the edge pixels. Empty =
  // every edge pixel a segment meets counts as crossed, whatever the direction.
  cv::Mat edge_normals;
};

// Whether the end-point margin (SegmentTestOptions::endpoint_margin_px) applies at b as well as
// at a: not when b is an intensity keypoint joining a cluster, which must not sit across an edge
// from the member it is reached from.
enum class MarginAtB { kYes, kNo };

/// Why a segment was (or was not) accepted. The first failing test is reported.
enum class SegmentVerdict {
  kContinuous,        // linked
  kCrossesEdge,       // the segment crosses a Canny-Deriche edge (lands on or steps diagonally
                      // through an edge pixel, running across it)
  kOutsideDepthBand,  // Eq. 6 violated
  kDepthStep,         // deviates from the interpolated depth by more than the step threshold
  kRoughPath,         // the samples' RMS deviation from the interpolation is too large
  kMissingDepth,      // too many samples without depth
  kOutsideImage,      // an end point is outside the image
};
const char* ToString(SegmentVerdict verdict);

struct SegmentCheck {
  SegmentVerdict verdict = SegmentVerdict::kContinuous;
  int samples = 0;  // samples tested for depth
  // Mean |z_sample - z_interpolated| over the tested samples, metres: the seed's "smallest
  // variation in depth" criterion used to rank accepted neighbours (0 when nothing was tested).
  float mean_deviation_m = 0.0F;
  float rms_deviation_m = 0.0F;
  bool Linked() const { return verdict == SegmentVerdict::kContinuous; }
};

/// Samples the depth along a -> b (pixels, OpenCV's convention) and tests it against the end-point
/// depths z_a, z_b (metres, > 0). End points with no sample between them (adjacent pixels) are
/// linked only if their depths pass Eq. 6's threshold.
SegmentCheck CheckSegment(const DepthView& view, const Eigen::Vector2f& a, float z_a,
                          const Eigen::Vector2f& b, float z_b, const SegmentTestOptions& options,
                          MarginAtB margin_at_b = MarginAtB::kYes);

/// The depth under a keypoint: its pixel's depth if valid, else the nearest (smallest) valid depth
/// of the 3x3 neighbourhood, as FeatureDetector attaches it (the nearer surface owns a corner).
/// Returns 0 when there is none or the pixel is outside the image. `source`, if given, receives the
/// pixel the depth was read at (the keypoint's rounded pixel, or the neighbour's).
float DepthUnder(const DepthView& view, const Eigen::Vector2f& pixel,
                 Eigen::Vector2f* source = nullptr);

}  // namespace cairn::clusters
