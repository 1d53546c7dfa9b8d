#pragma once
// Landmark faces of one frame: colour regions (colour_regions.h) lifted into 3D with the frame's
// depth (the depth camera takes the place of seed 003's laser scan and corner triangulation), a
// robust plane per region, the boundary intersected with that plane and seen down its normal,
// and the signatures of landmark_face.h.
#include <vector>

#include <opencv2/core.hpp>

#include "cairn/frontend/features.h"
#include "cairn/frontend/frame.h"
#include "cairn/loop_closure/colour_regions.h"
#include "cairn/loop_closure/landmark_face.h"
#include "cairn/loop_closure/plane_fit.h"

namespace cairn {

struct FaceExtractionOptions {
  ColourRegionOptions regions;
  PlaneFitOptions plane;
  // A region needs valid depth on at least this share of its pixels, in (0, 1].
  double min_depth_fraction = 0.5;
  // Depth noise along the ray, sigma = max(depth_sigma_min_m, depth_sigma_per_m2 * z^2): the
  // Kinect's model (Khoshelham & Elberink 2012; seed 002's accuracy growing with range).
  double depth_sigma_min_m = 0.002;
  double depth_sigma_per_m2 = 1.425e-3;
  int max_plane_points = 1500;       // depth pixels per region for the plane fit (evenly sampled)
  double min_inlier_fraction = 0.8;  // of those, within plane.inlier_sigmas: else not planar
  // Faces seen more obliquely than this (normal against the ray to the centroid) are dropped:
  // their boundary in the plane is too uncertain. Degrees in (0, 90).
  double max_incidence_deg = 75.0;
  // Boundary simplification (cv::approxPolyDP) tolerance as a share of the boundary's length in
  // the plane, in (0, 1).
  double polygon_tolerance = 0.02;
  int histogram_bins = 36;  // orientation bins over 180 degrees, >= 4
};

/// What happened to the regions of a frame; every region ends in exactly one count.
struct FaceExtractionReport {
  int regions = 0;        // colour regions above the size threshold
  int dropped_small = 0;  // components below it (not in `regions`)
  int without_depth = 0;  // too little valid depth
  int not_planar = 0;     // the robust plane left too many points out (or none could be fitted)
  int oblique = 0;        // seen beyond max_incidence_deg
  int faces = 0;
};

struct FrameFaces {
  std::vector<LandmarkFace> faces;  // keyframe_id -1
  FaceExtractionReport report;
  ColourRegions regions;  // the segmentation the faces came from (LandmarkFace::region_label)
};

/// The faces of a frame with a CV_8UC3 (or CV_8UC1) image and a CV_32F depth image. `keypoints`
/// (optional) are the frame's frontend keypoints; those with depth inside a face are attached to
/// it. A frame without depth gives no faces (every region counted without_depth). Throws
/// InputError for options out of range or an image and depth of different sizes.
FrameFaces ExtractFaces(const Frame& frame, const FeatureSet* keypoints = nullptr,
                        const FaceExtractionOptions& options = {});

}  // namespace cairn
