#pragma once
// Internal to the landmark clustering, exposed for its tests: depth-continuous regions of the
// foreground, bounded by the Canny-Deriche edges (seed 000 Sect. 3.2.1 steps 1-2 combined): region
// growing on depth decides which keypoints are connected without crossing a depth discontinuity
// (what Eqs. 4-7 test along a single segment, decided here for the whole surface at once).
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace cairn::clusters {

struct DepthRegionOptions {
  // Two 4-neighbouring foreground pixels belong to one surface when their depths differ by at most
  // step_m + step_per_m2 * z^2 (z the larger depth): a structured-light sensor's depth noise and
  // quantisation grow with z^2 (the Kinect model quantises in steps of 2.9e-3 z^2 m), and a
  // slanted surface changes depth by z tan(incidence) / f per pixel.
  float step_m = 0.01F;
  float step_per_m2 = 0.006F;
  int min_area_px = 150;  // smaller regions (specks between edges) are no surface
  // Creases (where two touching surfaces meet at an angle, with no depth step: a slab leaning on a
  // box) bound regions too: inverse depth 1/z is affine in the image on a plane, so its second
  // derivatives (smoothed with a Gaussian of crease_sigma_px) vanish on planes and peak on creases.
  // A pixel is on a crease when the norm of that Hessian, times z (the response falls with 1/z),
  // exceeds crease_threshold (1/px^2). 0 = no crease test.
  float crease_threshold = 0.0F;
  double crease_sigma_px = 3.0;
  // Only concave creases bound regions: where the larger eigenvalue of that Hessian (times z)
  // exceeds crease_threshold. On a surface seen from the camera, 1/z along an image line is the
  // interpolation of 1/z along the 3D chord (both are affine on planes), so 1/z is concave (both
  // eigenvalues <= 0) where the surface bulges toward the camera: the edges between the faces of
  // one box, a cylinder's mantle. Where two touching objects meet (a slab leaning on a box, debris
  // against it) the surface folds away from the camera, a valley: 1/z curves up across it.
  // false = every crease (the norm of the Hessian) bounds regions.
  bool crease_concave_only = false;
  // A region is split where it narrows to less than 2 neck_px + 1 pixels (two objects touching at
  // a corner or along a short contact): the parts of it that survive an erosion by a disc of
  // radius neck_px (bridging small holes: closed specks up to 3 (2 neck_px + 1) pixels, holes
  // without depth up to 8 (2 neck_px + 1)^2, as depth noise and a structured-light sensor's dark
  // texture leave them) seed the new regions, and every pixel joins the nearest seed of its region
  // (a region without one, a thin object, stays whole). 0 = off.
  int neck_px = 0;
};

struct DepthRegions {
  cv::Mat labels;  // CV_32SC1, 0 = no region (background, edge, depth step, speck), else 1..count
  int count = 0;
};

/// The regions of `valid` (CV_8UC1 foreground) pixels not on `edges` (CV_8UC1, may be empty) that
/// are 4-connected through depth-continuous neighbours. `depth` CV_32FC1 metres.
DepthRegions SegmentDepthRegions(const cv::Mat& depth, const cv::Mat& valid, const cv::Mat& edges,
                                 const DepthRegionOptions& options);

/// The crease strength |H(1/z)| * z per pixel (CV_32FC1; 0 outside `valid`), see crease_threshold;
/// with `concave_only`, max(0, largest eigenvalue of H(1/z)) * z (crease_concave_only).
cv::Mat CreaseStrength(const cv::Mat& depth, const cv::Mat& valid, double sigma_px,
                       bool concave_only = false);

/// The region under a pixel: its own label, else the label of the pixel within `radius_px` whose
/// depth is nearest to z (keypoints on a silhouette sit on the edge that bounds their region).
/// 0 when there is none.
int RegionAt(const DepthRegions& regions, const cv::Mat& depth, const Eigen::Vector2f& pixel,
             float z, int radius_px);

}  // namespace cairn::clusters
