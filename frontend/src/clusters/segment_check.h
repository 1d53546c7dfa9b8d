#pragma once
// Internal to the landmark clustering (depth_clusters.cpp), exposed for its tests: the depth test
// along the segment between two keypoints (seed 000 Sect. 3.2.1 step 4, Eqs. 4-7) and the depth
// lookup under a keypoint.
#include <Eigen/Core>
#include <opencv2/core.hpp>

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

struct SegmentCheckOptions {
  // Distance between depth samples along the segment, px (the seed's N = length / spacing).
  float sample_spacing_px = 1.0F;
  // Edge pixels this close to either end point are ignored, and so are samples without depth there:
  // keypoints of the depth image sit on corners and edges, so the discontinuity that made them a
  // keypoint runs through their neighbourhood (the depth tests still apply to these samples).
  float endpoint_margin_px = 3.0F;
  // false: no margin at b (an intensity keypoint joining a cluster, which must not sit across an
  // edge from the member it is reached from).
  bool margin_at_b = true;
  // An edge pixel is crossed when the segment runs within this angle of the edge's normal; a
  // segment closer to the edge's tangent runs along the boundary (the seed: "the most optimal path
  // for clustering would be to follow along the edge"), and the depth tests decide it.
  float crossing_angle_deg = 60.0F;
  // Eq. 6: every sample lies in [min(z_a, z_b) - t, max(z_a, z_b) + t] with
  // t = depth_threshold_m + depth_threshold_relative * max(z_a, z_b).
  float depth_threshold_m = 0.01F;
  float depth_threshold_relative = 0.01F;
  // Depth step test (Eq. 7's use of the stored sample depths): a sample may differ from the depth
  // interpolated between the end points by at most s = step_threshold_m + step_threshold_relative *
  // z_interpolated. The interpolation is linear in inverse depth, which is exact for a plane (1/z
  // is affine in the image), so a planar face passes whatever its slant. A value <= 0 for both
  // parts switches the test off.
  float step_threshold_m = 0.005F;
  float step_threshold_relative = 0.005F;
  // Eq. 7 as a test: the root-mean-square deviation of the samples from the interpolated depth may
  // be at most rms_threshold_m + rms_threshold_relative * z (z the larger end depth); the seed
  // ranks neighbours by this "variation in depth" and a fold between two surfaces (objects resting
  // against each other) raises it although no single sample steps far. Both 0 = off.
  float rms_threshold_m = 0.0025F;
  float rms_threshold_relative = 0.0005F;
  // Eq. 6 and the step test fail on this many consecutive violating samples: a surface boundary
  // moves a run of samples, sensor noise single ones.
  int min_violation_run = 2;
  // Fraction of the tested samples allowed without depth before the link is refused: a segment
  // along a silhouette strays into the background here and there, but a hole may hide what lies
  // between the two points (a segment across the background crosses its rim, an edge, anyway).
  float max_missing_fraction = 0.25F;
};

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
                          const Eigen::Vector2f& b, float z_b, const SegmentCheckOptions& options);

/// The depth under a keypoint: its pixel's depth if valid, else the nearest (smallest) valid depth
/// of the 3x3 neighbourhood, as FeatureDetector attaches it (the nearer surface owns a corner).
/// Returns 0 when there is none or the pixel is outside the image. `source`, if given, receives the
/// pixel the depth was read at (the keypoint's rounded pixel, or the neighbour's).
float DepthUnder(const DepthView& view, const Eigen::Vector2f& pixel, Eigen::Vector2f* source = nullptr);

}  // namespace cairn::clusters
