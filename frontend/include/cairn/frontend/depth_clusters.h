#pragma once
// Depth-based clustering of keypoints into landmark clusters (seed 000 Sect. 3.2.1 steps 1-4,
// Eqs. 4-7, and Sect. 3.2.2).
//
// 1. Background subtraction: pixels without valid depth in [min_depth_m, max_depth_m] (and, by
//    default, the pixels of the dominant plane) are background; depth keypoints on them are
//    removed.
// 2. Canny-Deriche edges of the depth image: the depth discontinuities.
// 3. From a start keypoint, a square window of half-side r grows until it holds keypoints not yet
//    clustered (nearest neighbours from a kd-tree); the cluster grows on from every keypoint it
//    links (region growing, as the seed repeats steps 3 and 4).
// 4. The segment to each neighbour is sampled for depth; it is a link when it does not cross an
//    edge, the samples lie in the end points' depth range widened by a threshold (Eqs. 4-6), and
//    they neither step away from nor scatter around the depth interpolated between the end points
//    (how the stored sample depths decide membership, Eq. 7). Each keypoint keeps its best links
//    (smallest depth change and sample variation). Members need min_connections links inside the
//    cluster; clusters are the connected components of what remains.
// Sect. 3.2.2: a cluster's boundary is the convex hull of its members; the intensity keypoints with
// depth inside it, reachable from a nearby member by a depth-continuous segment, form the landmark.
//
// Connectivity (ClusterConnectivity, default kRegions): "depth-continuous" in steps 4 and 3.2.2 is
// decided by region growing on depth bounded by the step-2 edges (depth_regions.h) rather than by
// sampling single segments: the foreground pixels off the edges that are 4-connected through
// neighbours without a depth step form regions; two keypoints are connected when they lie in the
// same region, and the intensity keypoints of a cluster's region form its landmark. Regions are
// the default because sensor noise fails single segments at random, so the segment test seldom
// finds the same object in two views (docs/frontend_tuning_log.md, "Connectivity").
// kSegments keeps the segment test of Eqs. 4-7 for both decisions.
#include <vector>

#include "cairn/frontend/features.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/landmark_cluster.h"

namespace cairn {

/// Step 4: when the segment between two keypoints is depth-continuous (Eqs. 4-7). The segment is
/// sampled for depth; it is a link when it does not cross an edge and its samples pass the tests
/// below.
struct SegmentTestOptions {
  // Distance between depth samples along the segment, px (the seed's N = length / spacing).
  float sample_spacing_px = 1.0F;
  // Edge pixels (and missing depth) this close to an end point are ignored: a depth keypoint sits
  // on the discontinuity that made it (the depth tests still apply to these samples). An intensity
  // keypoint joining a cluster (Sect. 3.2.2) gets no margin: it must not sit across an edge from
  // the member it is reached from.
  float endpoint_margin_px = 3.0F;
  // An edge pixel is crossed when the segment runs within this angle of the edge's normal; a
  // segment closer to the edge's tangent runs along the boundary (the seed: "the most optimal path
  // for clustering would be to follow along the edge"), and the depth tests decide it. Degrees, [0,
  // 90].
  float crossing_angle_deg = 60.0F;
  // Eq. 6: every sample lies in [min(z_a, z_b) - t, max(z_a, z_b) + t] with
  // t = depth_threshold_m + depth_threshold_relative * max(z_a, z_b).
  float depth_threshold_m = 0.01F;
  float depth_threshold_relative = 0.01F;
  // Depth step (Eq. 7's use of the stored sample depths): a sample may differ from the depth
  // interpolated between the end points by at most step_threshold_m + step_threshold_relative *
  // z_interpolated. The interpolation is linear in inverse depth, exact on planes (1/z is affine in
  // the image), so a planar face passes whatever its slant. Both 0 = off.
  float step_threshold_m = 0.005F;
  float step_threshold_relative = 0.005F;
  // Eq. 7 as a test: the RMS deviation of the samples from the interpolated depth at most
  // rms_threshold_m + rms_threshold_relative * z (z the larger end depth). The seed ranks
  // neighbours by this "variation in depth"; a fold between two touching surfaces raises it
  // although no single sample steps far. Both 0 = off. Metres and a fraction of z, >= 0; the
  // defaults admit the noise of a Kinect-class sensor and reject folds of a few millimetres.
  float rms_threshold_m = 0.0025F;
  float rms_threshold_relative = 0.0005F;
  // Eq. 6 and the step test fail on this many consecutive violating samples (a boundary moves a run
  // of samples, sensor noise single ones).
  int min_violation_run = 2;
  // Fraction of the tested samples that may lack depth or lie in the background (a segment along a
  // silhouette strays out here and there; one across the background crosses its rim, an edge).
  float max_missing_fraction = 0.25F;
};

enum class ClusterConnectivity {
  kRegions,   // same depth-continuous region (region growing bounded by the Canny-Deriche edges)
  kSegments,  // the segment between the two passes the step-4 test (SegmentTestOptions)
};

struct DepthClusterOptions {
  // Step 1: background subtraction, the sensor's working range (metres). Pixels outside it (or
  // without valid depth) are background for every later step, keypoints on them are removed.
  float min_depth_m = 0.3F;
  float max_depth_m = 4.0F;
  // Step 1, extended: the dominant plane of the foreground (RANSAC) is background too when it holds
  // at least support_plane_min_fraction of the foreground pixels; its pixels are those within
  // support_plane_distance_m + support_plane_distance_relative * z. The seed's range cut assumes a
  // sensor facing the rubble; a camera looking down at it (our trajectories) sees the floor inside
  // the working range, and every object on it would be depth-continuous with every other.
  bool remove_support_plane = true;
  float support_plane_distance_m = 0.015F;
  float support_plane_distance_relative = 0.005F;
  float support_plane_min_fraction = 0.2F;
  // The support plane has at most this fraction of the sampled foreground behind it (farther from
  // the camera than 3x its inlier distance), in [0, 1]; 1 = off. It keeps the floor, not the
  // largest face of an object that fills much of the view, as the plane.
  float support_plane_max_behind_fraction = 0.05F;

  // Step 2: Canny-Deriche. alpha (1/px) is the Deriche filter's sharpness (larger = less
  // smoothing), omega (> 0, small) its oscillation (-> 0 gives Deriche's original filter). The
  // hysteresis thresholds are the heights of the depth steps (metres) whose response they equal.
  double deriche_alpha = 1.0;
  double deriche_omega = 0.01;
  float edge_low_step_m = 0.02F;
  float edge_high_step_m = 0.04F;

  // Steps 3-4 and Sect. 3.2.2: how connectivity is decided (see the top of the file).
  ClusterConnectivity connectivity = ClusterConnectivity::kRegions;
  // kRegions: two 4-neighbouring pixels are on one surface when their depths differ by at most
  // region_step_m + region_step_per_m2 * z^2 (metres, metres per m^2, >= 0; depth noise and
  // quantisation grow with z^2, and the limit must stay above a Kinect-class quantisation step so
  // that faces are not cut into strips); regions smaller than region_min_area_px are dropped. A
  // depth keypoint on a silhouette (on the edge that bounds its region) takes the region within
  // region_search_px whose depth is nearest its own.
  float region_step_m = 0.01F;
  float region_step_per_m2 = 0.006F;
  int region_min_area_px = 150;
  int region_search_px = 3;
  // kRegions: creases bound regions too (two touching surfaces at an angle, no depth step: a slab
  // leaning on a box), where |Hessian of 1/z| * z, 1/z smoothed by a Gaussian of
  // region_crease_sigma_px, exceeds region_crease_threshold (1/px^2, >= 0; 1/z is
  // affine in the image on a plane, so flat faces stay near 0). 0 = off.
  float region_crease_threshold = 1e-3F;
  double region_crease_sigma_px = 3.0;
  // kRegions: true = only concave creases bound regions (depth_regions.h: a valley seen from the
  // camera, where two touching objects meet), so the convex edges between the faces of one box do
  // not cut it into one region per face. Off by default: the valleys between touching objects are
  // not continuous, and objects leak into each other through their gaps.
  bool region_crease_concave_only = false;
  // kRegions: a region is split where it narrows to less than 2 region_neck_px + 1 pixels (two
  // objects that touch at a corner or along a short contact, with neither a depth step nor a
  // crease between them); no pixel is lost, each joins the part nearest to it (depth_regions.h).
  // Pixels, >= 0; 0 = off. Larger necks break thin objects up.
  int region_neck_px = 4;
  // kRegions: a region is a cluster only when it holds a link component of depth keypoints (the
  // seed's depth cluster); false = every region with min_cluster_keypoints keypoints is one (a face
  // bounded by creases often has no depth keypoint of its own: they sit on its silhouette).
  bool region_requires_depth_members = false;

  // Depth keypoints within merge_radius_px (pixels, >= 0) of each other (and within
  // segment.depth_threshold_m in depth) are one node: SIFT finds a corner at several scales, and a
  // clump is one point of the surface.
  float merge_radius_px = 4.0F;

  // Steps 3-4: the growing square search window (half-side r, pixels) around a keypoint starts at
  // window_initial_px and grows by window_step_px (at most to window_max_px) until it holds
  // links_per_keypoint neighbours, not yet clustered, reached along depth-continuous segments; the
  // keypoint links to the best of them (smallest depth change plus sample variation) and the
  // cluster grows on from each. Members already in the cluster inside the window are linked too.
  float window_initial_px = 8.0F;
  float window_step_px = 8.0F;
  float window_max_px = 160.0F;
  int links_per_keypoint = 3;

  // Step 4: the test of the segment between two keypoints (also used for the assignment of
  // Sect. 3.2.2, below).
  SegmentTestOptions segment;

  // Membership (Eq. 7): links a member needs inside its cluster, and the smallest cluster kept.
  int min_connections = 2;
  int min_cluster_members = 3;  // depth keypoints

  // Sect. 3.2.2: an intensity keypoint inside a boundary joins the cluster if a segment from one of
  // its `assignment_neighbours` nearest members passes the step-4 test (drops background seen
  // through the hull's concavities); with several candidate clusters, the one whose member is
  // nearest in depth wins. false = every keypoint inside the hull joins.
  bool assignment_requires_continuity = true;
  // Intensity keypoints within this many pixels of the background or of a depth edge are dropped:
  // they straddle a boundary (the descriptor mixes two surfaces, and what shows behind an edge
  // changes with the viewpoint).
  int keypoint_clearance_px = 2;
  int assignment_neighbours = 3;
  // Intensity keypoints needed for a landmark, >= 1 (3 = the seed's minimum, Sect. 3.2.2). Small
  // clusters seldom show the 3 matches the seed's rule needs; the seed's landmarks are
  // object-scale.
  int min_cluster_keypoints = 10;
  // kRegions: regions with at least this many keypoints, but fewer than min_cluster_keypoints, are
  // weak clusters (LandmarkCluster::weak): matchable, no landmarks. A cluster that finds no partner
  // in the keyframe usually has a region of its object there with too few keypoints (an object near
  // the border, farther away, or cut differently). 0 or >= min_cluster_keypoints = none.
  int min_weak_cluster_keypoints = 3;
};

/// Step 1 on pixels: CV_8UC1, 255 on the foreground (valid depth inside the working range, off the
/// support plane when options.remove_support_plane). Throws InputError as ClusterLandmarks.
cv::Mat DepthForegroundMask(const Frame& frame, const DepthClusterOptions& options = {});

/// The image to detect the depth keypoints on. The seed subtracts the background before it computes
/// them: DepthToGrey over the foreground's own depth range (near = dark), the background painted
/// white (far), so that the silhouettes of near objects stand out (DepthToGrey's 0 for "no depth"
/// is the colour of the nearest surfaces). CV_8UC1. Depth grey images have little texture: SIFT
/// needs a contrast threshold well below its default on them and no cap on the count.
cv::Mat ForegroundDepthGrey(const Frame& frame, const DepthClusterOptions& options = {});
/// As above from the frame's DepthForegroundMask, computed once by a caller that needs it for
/// several steps. Throws InputError when it is not CV_8UC1 of the frame's size.
cv::Mat ForegroundDepthGrey(const Frame& frame, const cv::Mat& foreground);

/// Clusters `depth_features` (detected on ForegroundDepthGrey of the frame) and assigns the
/// intensity keypoints inside each cluster boundary. Keypoints outside every cluster are dropped
/// and counted. Depth comes from `frame.depth` inside DepthForegroundMask (the pixel under a
/// keypoint, or the nearest such depth of its 3x3 neighbourhood). A frame without depth gives no
/// clusters.
/// Throws InputError for an empty frame, depth that is not CV_32FC1, mismatched image sizes,
/// keypoints outside the image, descriptor rows that do not match the keypoints, or invalid
/// options. `foreground`: the frame's DepthForegroundMask with these options when the caller has it
/// (empty: computed here); InputError when it is not CV_8UC1 of the frame's size.
std::vector<LandmarkCluster> ClusterLandmarks(const Frame& frame, const FeatureSet& depth_features,
                                              const FeatureSet& intensity_features,
                                              const DepthClusterOptions& options = {},
                                              ClusteringReport* report = nullptr,
                                              const cv::Mat& foreground = cv::Mat());

}  // namespace cairn
