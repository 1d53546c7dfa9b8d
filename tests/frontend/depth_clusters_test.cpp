// Landmark clusters from depth keypoints (seed 000 Sect. 3.2): outcomes against the synthetic
// scenes' exact object ids, the segment test of Eqs. 4-7, the membership rule, bad input.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "../../frontend/src/clusters/depth_edges.h"
#include "../../frontend/src/clusters/depth_regions.h"
#include "../../frontend/src/clusters/link_graph.h"
#include "../../frontend/src/clusters/segment_check.h"
#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/sequence.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/frontend/depth_clusters.h"
#include "cairn/frontend/features.h"
#include "cairn/graph/error.h"

namespace cairn {
namespace {

using clusters::CheckSegment;
using clusters::DepthView;
using clusters::SegmentCheck;
using clusters::SegmentVerdict;
using clusters::ToString;

// ---- synthetic frames --------------------------------------------------------------------------

// Two textured boxes at different depths (fronts 1.05 m and 1.6 m away) before a wall at 3 m, seen
// level: every pair of objects is separated by a depth step. Object ids: wall 1, boxes 2 and 3.
const synthetic::Scene& TwoBoxScene() {
  static const synthetic::Scene scene = synthetic::ParseSceneJson(R"({
    "primitives": [
      {"kind": "box", "role": "wall", "object_id": 1, "position": [3.05, 0, 1], "size": [0.1, 6, 4]},
      {"kind": "box", "object_id": 2, "position": [1.25, 0.12, 1.0], "rotation_vector": [0, 0, 0.5],
       "size": [0.3, 0.35, 0.35]},
      {"kind": "box", "object_id": 3, "position": [1.85, -0.22, 1.05], "rotation_vector": [0, 0, -0.4],
       "size": [0.4, 0.5, 0.5]}
    ]})",
                                                                  "two_boxes");
  return scene;
}

// Three boxes standing on a floor (id 1), seen from 1 m above and looking down 50 degrees: the
// boxes touch the floor, so only the support plane separates them from it.
const synthetic::Scene& BoxesOnFloorScene() {
  static const synthetic::Scene scene = synthetic::ParseSceneJson(R"({
    "primitives": [
      {"kind": "box", "role": "floor", "object_id": 1, "position": [0, 0, -0.05], "size": [8, 8, 0.1]},
      {"kind": "box", "object_id": 2, "position": [1.0, 0.25, 0.15], "rotation_vector": [0, 0, 0.4],
       "size": [0.3, 0.3, 0.3]},
      {"kind": "box", "object_id": 3, "position": [1.2, -0.3, 0.1], "rotation_vector": [0, 0, -0.3],
       "size": [0.25, 0.35, 0.2]},
      {"kind": "box", "object_id": 4, "position": [1.6, 0.05, 0.2], "size": [0.3, 0.5, 0.4]}
    ]})",
                                                                  "boxes_on_floor");
  return scene;
}

synthetic::SimulatedFrame RenderFrame(
    const synthetic::Scene& scene, const Pose3& T_world_camera,
    synthetic::SensorModel model = synthetic::SensorModel::kNone) {
  synthetic::SensorConfig sensor;
  sensor.model = model;
  return synthetic::SimulateFrame(scene, synthetic::SyntheticCamera(640, 480, model),
                                  T_world_camera, 0.0, sensor,
                                  /*seed=*/7);
}

synthetic::SimulatedFrame TwoBoxFrame() {
  return RenderFrame(TwoBoxScene(), synthetic::LookPose({0.0, 0.0, 1.0}, 0.0, 0.0));
}

const synthetic::Scene& RubbleScene() {
  static const synthetic::Scene scene = synthetic::GenerateRubbleScene(synthetic::SceneOptions{});
  return scene;
}

struct Detected {
  FeatureSet depth;      // SIFT on the depth grey image of the foreground (seed Sect. 3.2.1 step 1)
  FeatureSet intensity;  // SIFT on the intensity image
};

// The detection the seed implies: background subtracted first, then SIFT on the depth grey image
// of the foreground (ForegroundDepthGrey) and on the intensity image. Depth images have little
// contrast, so the depth detector uses a lower contrast threshold and keeps every keypoint.
Detected DetectFeatures(const Frame& frame, const DepthClusterOptions& options = {}) {
  FeatureOptions depth_options;
  depth_options.sift_contrast_threshold = 0.005;
  depth_options.max_features = 0;
  const FeatureDetector depth_detector(depth_options);
  // All intensity keypoints: with the strongest 1500 only, the speckled wall and floor textures
  // leave some objects without any.
  FeatureOptions intensity_options;
  intensity_options.max_features = 0;
  const FeatureDetector intensity_detector(intensity_options);
  const cv::Mat valid = frame.ValidMask();
  Detected d;
  d.depth = depth_detector.Detect(ForegroundDepthGrey(frame, options), {}, frame.depth, valid,
                                  frame.camera);
  d.intensity =
      intensity_detector.Detect(IntensityImage(frame), {}, frame.depth, valid, frame.camera);
  return d;
}

int ObjectAt(const FrameTruth& truth, const Eigen::Vector2f& pixel) {
  const int u = static_cast<int>(std::lround(pixel.x())),
            v = static_cast<int>(std::lround(pixel.y()));
  return truth.object_ids.at<int>(v, u);
}

// The object ids within `radius` pixels of a keypoint.
std::set<int> ObjectsNear(const FrameTruth& truth, const Eigen::Vector2f& pixel, int radius) {
  std::set<int> ids;
  const int u0 = static_cast<int>(std::lround(pixel.x())),
            v0 = static_cast<int>(std::lround(pixel.y()));
  for (int v = std::max(0, v0 - radius); v <= std::min(truth.object_ids.rows - 1, v0 + radius); ++v)
    for (int u = std::max(0, u0 - radius); u <= std::min(truth.object_ids.cols - 1, u0 + radius);
         ++u)
      ids.insert(truth.object_ids.at<int>(v, u));
  return ids;
}

void AddEdges(DepthView& view) {
  const clusters::DepthEdgeMap map =
      clusters::DepthEdges(view.depth, view.valid, clusters::DepthEdgeOptions{});
  view.edges = map.edges;
  view.edge_normals = map.normals;
}

// The view ClusterLandmarks works in: the frame's depth within the foreground, with edges.
DepthView ViewOf(const Frame& frame, const DepthClusterOptions& options = {}) {
  DepthView view;
  view.depth = frame.depth;
  view.valid = DepthForegroundMask(frame, options);
  AddEdges(view);
  return view;
}

std::set<int> MemberObjects(const FrameTruth& truth, const LandmarkCluster& c,
                            const FeatureSet& depth) {
  std::set<int> ids;
  for (int m : c.depth_members) ids.insert(ObjectAt(truth, depth.keypoints[m].pixel));
  return ids;
}
std::set<int> KeypointObjects(const FrameTruth& truth, const LandmarkCluster& c,
                              const FeatureSet& intensity) {
  std::set<int> ids;
  for (int k : c.keypoints) ids.insert(ObjectAt(truth, intensity.keypoints[k].pixel));
  return ids;
}

void ExpectReportAddsUp(const ClusteringReport& r, const std::vector<LandmarkCluster>& clusters,
                        const Detected& d) {
  EXPECT_EQ(r.depth_keypoints, static_cast<int>(d.depth.size()));
  EXPECT_EQ(r.clusters, static_cast<int>(clusters.size()));
  EXPECT_EQ(r.keypoints_kept + r.keypoints_dropped, static_cast<int>(d.intensity.size()));
  int kept = 0, linked = 0;
  std::set<int> seen_keypoints, seen_members;
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    EXPECT_EQ(clusters[c].id, static_cast<int>(c));
    kept += static_cast<int>(clusters[c].keypoints.size());
    linked += static_cast<int>(clusters[c].depth_members.size());
    for (int k : clusters[c].keypoints)
      EXPECT_TRUE(seen_keypoints.insert(k).second) << "keypoint " << k << " twice";
    for (int m : clusters[c].depth_members)
      EXPECT_TRUE(seen_members.insert(m).second) << "member " << m << " twice";
  }
  EXPECT_EQ(r.keypoints_kept, kept);
  EXPECT_EQ(r.linked, linked);
  EXPECT_LE(r.linked + r.background_removed, r.depth_keypoints);
}

// ---- the segment test (Eqs. 4-7) ---------------------------------------------------------------

cv::Mat ConstantDepth(float z) { return cv::Mat(60, 100, CV_32FC1, cv::Scalar(z)); }

TEST(DepthClusterSegment, FlatSurfaceIsContinuous) {
  DepthView view;
  view.depth = ConstantDepth(1.0F);
  const SegmentCheck check =
      CheckSegment(view, {10, 30}, 1.0F, {90, 30}, 1.0F, SegmentTestOptions{});
  EXPECT_TRUE(check.Linked()) << ToString(check.verdict);
  EXPECT_GT(check.samples, 70);
  EXPECT_LT(check.mean_deviation_m, 1e-6F);
}

TEST(DepthClusterSegment, SlantedPlaneIsContinuousWhateverItsSlant) {
  // A plane z = 1 / (a + b u): 1/z affine in the image, depth from 0.8 m to 2.4 m along the row.
  DepthView view;
  view.depth = ConstantDepth(1.0F);
  for (int v = 0; v < view.depth.rows; ++v)
    for (int u = 0; u < view.depth.cols; ++u)
      view.depth.at<float>(v, u) = 1.0F / (1.25F - 0.00833F * static_cast<float>(u));
  const float za = view.depth.at<float>(30, 5), zb = view.depth.at<float>(30, 95);
  const SegmentCheck check = CheckSegment(view, {5, 30}, za, {95, 30}, zb, SegmentTestOptions{});
  EXPECT_TRUE(check.Linked()) << ToString(check.verdict);
  EXPECT_LT(check.rms_deviation_m, 1e-4F);
}

TEST(DepthClusterSegment, SegmentAcrossADepthDiscontinuityIsNotLinked) {
  // Both ends at 1.0 m; a 0.5 m nearer strip (an object in front) lies between them.
  DepthView view;
  view.depth = ConstantDepth(1.0F);
  view.depth.colRange(45, 55).setTo(0.5F);
  const Eigen::Vector2f a(10, 30), b(90, 30);
  // Without edges, Eq. 6 catches it: the strip is outside [1.0 - t, 1.0 + t].
  EXPECT_EQ(CheckSegment(view, a, 1.0F, b, 1.0F, {}).verdict, SegmentVerdict::kOutsideDepthBand);
  // With the Canny-Deriche edges, the first edge pixel stops it.
  AddEdges(view);
  EXPECT_GT(cv::countNonZero(view.edges.colRange(40, 60)), 2 * 50)
      << "both sides of the strip are edges";
  EXPECT_EQ(cv::countNonZero(view.edges.colRange(0, 35)), 0)
      << "no edges on the flat part or the border";
  EXPECT_EQ(CheckSegment(view, a, 1.0F, b, 1.0F, {}).verdict, SegmentVerdict::kCrossesEdge);
  // A segment on one side of the strip is still linked.
  EXPECT_TRUE(CheckSegment(view, {5, 10}, 1.0F, {35, 50}, 1.0F, {}).Linked());
}

TEST(DepthClusterSegment, SegmentAlongAnEdgeIsLinkedAcrossItIsNot) {
  // A near block (0.6 m) in the top-left corner of a 1.0 m plane. Keypoints on the depth image sit
  // right at such boundaries; a segment running along the block's bottom edge, on either side of
  // it, follows the edge (the seed's preferred path) and is linked; one going across it is not.
  DepthView view;
  view.depth = ConstantDepth(1.0F);
  view.depth(cv::Rect(0, 0, 60, 30)).setTo(0.6F);
  AddEdges(view);
  ASSERT_GT(cv::countNonZero(view.edges.row(29)) + cv::countNonZero(view.edges.row(30)), 40);
  EXPECT_TRUE(CheckSegment(view, {5, 29}, 0.6F, {55, 29}, 0.6F, {}).Linked()) << "block side";
  EXPECT_TRUE(CheckSegment(view, {5, 30}, 1.0F, {55, 30}, 1.0F, {}).Linked()) << "plane side";
  EXPECT_FALSE(CheckSegment(view, {30, 20}, 0.6F, {30, 45}, 1.0F, {}).Linked());
  // The edge alone stops it (depth tests widened until they would pass it).
  SegmentTestOptions edges_only;
  edges_only.depth_threshold_m = 10.0F;
  edges_only.step_threshold_m = 10.0F;
  edges_only.rms_threshold_m = 10.0F;
  EXPECT_EQ(CheckSegment(view, {30, 20}, 0.6F, {30, 45}, 1.0F, edges_only).verdict,
            SegmentVerdict::kCrossesEdge);
  EXPECT_EQ(CheckSegment(view, {30, 20}, 0.6F, {38, 45}, 1.0F, edges_only).verdict,
            SegmentVerdict::kCrossesEdge);
  // Adjacent pixels across the boundary: nothing to sample, the end depths decide.
  EXPECT_EQ(CheckSegment(view, {30, 29}, 0.6F, {30, 30}, 1.0F, {}).verdict,
            SegmentVerdict::kOutsideDepthBand);
}

TEST(DepthClusterSegment, StepBetweenEndDepthsIsNotLinked) {
  // Left 1.0 m, right 1.3 m: every sample is inside Eq. 6's band [1.0, 1.3], but the depth jumps
  // away from the interpolation between the two ends.
  DepthView view;
  view.depth = ConstantDepth(1.0F);
  view.depth.colRange(50, 100).setTo(1.3F);
  EXPECT_EQ(CheckSegment(view, {10, 30}, 1.0F, {90, 30}, 1.3F, {}).verdict,
            SegmentVerdict::kDepthStep);
  SegmentTestOptions band_only;
  band_only.step_threshold_m = band_only.step_threshold_relative = 0.0F;
  band_only.rms_threshold_m = band_only.rms_threshold_relative = 0.0F;
  EXPECT_TRUE(CheckSegment(view, {10, 30}, 1.0F, {90, 30}, 1.3F, band_only).Linked())
      << "Eq. 6 alone cannot see a step between the end depths";
}

TEST(DepthClusterSegment, FoldBetweenTwoSurfacesIsRough) {
  // A shallow ridge (two planes meeting 8 mm above the chord, as where two objects rest against
  // each other): no sample leaves Eq. 6's band or steps beyond the step threshold, but the samples'
  // RMS deviation from the interpolation (the seed's "variation in depth") is 4.6 mm.
  DepthView view;
  view.depth = ConstantDepth(1.0F);
  for (int u = 0; u < 100; ++u)
    view.depth.col(u).setTo(1.0F -
                            0.008F * (1.0F - std::abs(static_cast<float>(u) - 50.0F) / 40.0F) *
                                (std::abs(static_cast<float>(u) - 50.0F) <= 40.0F ? 1.0F : 0.0F));
  const SegmentCheck check = CheckSegment(view, {10, 30}, 1.0F, {90, 30}, 1.0F, {});
  EXPECT_EQ(check.verdict, SegmentVerdict::kRoughPath);
  EXPECT_NEAR(check.rms_deviation_m, 0.008 / std::sqrt(3.0), 5e-4);
  SegmentTestOptions no_rms;
  no_rms.rms_threshold_m = no_rms.rms_threshold_relative = 0.0F;
  EXPECT_TRUE(CheckSegment(view, {10, 30}, 1.0F, {90, 30}, 1.0F, no_rms).Linked());
}

TEST(DepthClusterSegment, DiagonalEdgeLineCannotBeSlippedThrough) {
  // A one-pixel anti-diagonal edge line (8-connected); the segment along the main diagonal passes
  // between two of its pixels without landing on one.
  DepthView view;
  view.depth = ConstantDepth(1.0F);
  view.edges = cv::Mat(60, 100, CV_8UC1, cv::Scalar(0));
  for (int k = 0; k < 60; ++k) view.edges.at<unsigned char>(k, 59 - k) = 255;
  EXPECT_EQ(CheckSegment(view, {10, 10}, 1.0F, {50, 50}, 1.0F, {}).verdict,
            SegmentVerdict::kCrossesEdge);
}

TEST(DepthClusterSegment, HolesAndEndpointMargins) {
  // A hole as wide as half the segment hides what is between the ends; a narrow one is tolerated
  // (max_missing_fraction), its rim being an edge in the full pipeline anyway.
  DepthView view;
  view.depth = ConstantDepth(1.0F);
  view.depth.colRange(30, 70).setTo(0.0F);
  EXPECT_EQ(CheckSegment(view, {10, 30}, 1.0F, {90, 30}, 1.0F, {}).verdict,
            SegmentVerdict::kMissingDepth);
  view.depth = ConstantDepth(1.0F);
  view.depth.colRange(48, 52).setTo(0.0F);
  EXPECT_TRUE(CheckSegment(view, {10, 30}, 1.0F, {90, 30}, 1.0F, {}).Linked());
  view.valid = cv::Mat(60, 100, CV_8UC1, cv::Scalar(255));
  AddEdges(view);
  EXPECT_EQ(CheckSegment(view, {10, 30}, 1.0F, {90, 30}, 1.0F, {}).verdict,
            SegmentVerdict::kCrossesEdge);
  // Edges next to an end point are not tested: a keypoint sits on the discontinuity that made it.
  view = DepthView{};
  view.depth = ConstantDepth(1.0F);
  view.depth.colRange(0, 12).setTo(2.0F);
  AddEdges(view);
  EXPECT_TRUE(CheckSegment(view, {12, 30}, 1.0F, {60, 30}, 1.0F, {}).Linked());
  EXPECT_EQ(CheckSegment(view, {-5, 30}, 1.0F, {60, 30}, 1.0F, {}).verdict,
            SegmentVerdict::kOutsideImage);
}

// ---- depth regions (connectivity by region growing bounded by the edges) -----------------------

// A plane at z0 seen frontally with a "roof" ridge: depth falls linearly towards column `ridge`
// from both sides (a crease, no depth step), and a block at 0.6 m in the lower right corner.
cv::Mat RoofWithBlock(float noise_m, std::uint64_t seed) {
  cv::Mat depth(120, 200, CV_32FC1);
  cv::RNG rng(seed);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      float z =
          1.2F - 0.003F * static_cast<float>(std::abs(u - 100));  // ridge (farthest) at u = 100
      if (u >= 150 && v >= 80) z = 0.6F;                          // the block
      depth.at<float>(v, u) = z + static_cast<float>(rng.gaussian(noise_m));
    }
  return depth;
}

int RegionCount(const clusters::DepthRegions& r, const cv::Rect& box) {
  std::set<int> labels;
  for (int v = box.y; v < box.y + box.height; ++v)
    for (int u = box.x; u < box.x + box.width; ++u)
      if (r.labels.at<int>(v, u) > 0) labels.insert(r.labels.at<int>(v, u));
  return static_cast<int>(labels.size());
}

TEST(DepthClusterRegions, StepsAndCreasesBoundRegionsNoiseDoesNot) {
  for (float noise : {0.0F, 0.002F}) {  // exact, and Kinect-like noise at 1 m
    const cv::Mat depth = RoofWithBlock(noise, 3);
    const cv::Mat valid(depth.size(), CV_8UC1, cv::Scalar(255));
    const clusters::DepthEdgeMap edges =
        clusters::DepthEdges(depth, valid, clusters::DepthEdgeOptions{});
    clusters::DepthRegionOptions options;
    options.crease_threshold = DepthClusterOptions{}.region_crease_threshold;
    const clusters::DepthRegions r =
        clusters::SegmentDepthRegions(depth, valid, edges.edges, options);
    const cv::Rect left(10, 10, 80, 60), right(110, 10, 30, 60), block(160, 90, 35, 25);
    // Each face is one region (noise neither splits nor speckles it away) ...
    EXPECT_EQ(RegionCount(r, left), 1) << "noise " << noise;
    EXPECT_EQ(RegionCount(r, right), 1) << "noise " << noise;
    EXPECT_EQ(RegionCount(r, block), 1) << "noise " << noise;
    // ... and the crease and the step separate them.
    const int l = r.labels.at<int>(40, 50), rr = r.labels.at<int>(40, 125),
              b = r.labels.at<int>(100, 175);
    EXPECT_NE(l, rr) << "the ridge is a crease";
    EXPECT_NE(rr, b) << "the block is 0.3 m and more nearer";
    EXPECT_NE(l, b);
    // The crease test off: the ridge no longer separates the two roof faces.
    options.crease_threshold = 0.0F;
    const clusters::DepthRegions no_crease =
        clusters::SegmentDepthRegions(depth, valid, edges.edges, options);
    EXPECT_EQ(no_crease.labels.at<int>(40, 50), no_crease.labels.at<int>(40, 125))
        << "noise " << noise;
  }
}

TEST(DepthClusterRegions, OnlyConcaveCreasesBoundRegions) {
  // The roof's ridge is a valley seen from the camera (farthest at u = 100), as where two touching
  // objects meet; turned over (nearest at u = 100) it is a convex edge, as between two faces of one
  // box.
  for (float noise : {0.0F, 0.002F}) {
    const cv::Mat valley = RoofWithBlock(noise, 5);
    cv::Mat ridge = valley.clone();
    for (int v = 0; v < ridge.rows; ++v)
      for (int u = 0; u < ridge.cols; ++u)
        if (!(u >= 150 && v >= 80)) ridge.at<float>(v, u) = 2.4F - valley.at<float>(v, u);
    const cv::Mat valid(valley.size(), CV_8UC1, cv::Scalar(255));
    clusters::DepthRegionOptions options;
    options.crease_threshold = DepthClusterOptions{}.region_crease_threshold;
    options.crease_concave_only = true;
    for (const cv::Mat* depth :
         {static_cast<const cv::Mat*>(&valley), static_cast<const cv::Mat*>(&ridge)}) {
      const clusters::DepthEdgeMap edges =
          clusters::DepthEdges(*depth, valid, clusters::DepthEdgeOptions{});
      const clusters::DepthRegions r =
          clusters::SegmentDepthRegions(*depth, valid, edges.edges, options);
      const int l = r.labels.at<int>(40, 50), rr = r.labels.at<int>(40, 125);
      EXPECT_GT(l, 0) << "noise " << noise;
      EXPECT_GT(rr, 0) << "noise " << noise;
      if (depth == &valley)
        EXPECT_NE(l, rr) << "the valley bounds the regions, noise " << noise;
      else
        EXPECT_EQ(l, rr) << "the convex ridge does not, noise " << noise;
      EXPECT_NE(rr, r.labels.at<int>(100, 175)) << "the step to the block still does";
    }
    // Every crease: the convex ridge bounds regions too.
    options.crease_concave_only = false;
    const clusters::DepthEdgeMap edges =
        clusters::DepthEdges(ridge, valid, clusters::DepthEdgeOptions{});
    const clusters::DepthRegions all =
        clusters::SegmentDepthRegions(ridge, valid, edges.edges, options);
    EXPECT_NE(all.labels.at<int>(40, 50), all.labels.at<int>(40, 125)) << "noise " << noise;
  }
}

// Labelled pixels, and whether every pixel of `valid` is labelled.
int LabelledPixels(const clusters::DepthRegions& r) { return cv::countNonZero(r.labels > 0); }

TEST(DepthClusterRegions, NecksSplitRegionsHolesAndThinObjectsDoNot) {
  // A frontal plane at 1 m seen through a mask: two 50 px squares joined by a bridge 4 px wide,
  // a square perforated by single pixels without depth (a structured-light sensor's dark
  // texture), and a bar 6 px wide (too thin for any core).
  const cv::Mat depth(120, 260, CV_32FC1, cv::Scalar(1.0F));
  cv::Mat valid(depth.size(), CV_8UC1, cv::Scalar(0));
  valid(cv::Rect(10, 10, 50, 50)).setTo(255);
  valid(cv::Rect(80, 10, 50, 50)).setTo(255);
  valid(cv::Rect(60, 30, 20, 4)).setTo(255);  // the bridge
  valid(cv::Rect(150, 10, 60, 60)).setTo(255);
  for (int v = 12; v < 68; v += 5)
    for (int u = 152; u < 208; u += 5) valid.at<unsigned char>(v, u) = 0;
  valid(cv::Rect(230, 10, 6, 100)).setTo(255);  // the bar
  clusters::DepthRegionOptions options;
  const clusters::DepthRegions whole =
      clusters::SegmentDepthRegions(depth, valid, cv::Mat(), options);
  EXPECT_EQ(whole.labels.at<int>(35, 35), whole.labels.at<int>(35, 105))
      << "without the split the bridge joins them";
  options.neck_px = 4;
  const clusters::DepthRegions split =
      clusters::SegmentDepthRegions(depth, valid, cv::Mat(), options);
  EXPECT_GT(split.labels.at<int>(35, 35), 0);
  EXPECT_GT(split.labels.at<int>(35, 105), 0);
  EXPECT_NE(split.labels.at<int>(35, 35), split.labels.at<int>(35, 105)) << "the bridge is a neck";
  EXPECT_EQ(RegionCount(split, cv::Rect(150, 10, 60, 60)), 1)
      << "single-pixel holes do not cut a surface";
  EXPECT_EQ(RegionCount(split, cv::Rect(230, 10, 6, 100)), 1) << "a thin object stays one region";
  EXPECT_EQ(split.count, 4);
  // No pixel is lost: the bridge's pixels join the nearer square.
  EXPECT_EQ(LabelledPixels(split), LabelledPixels(whole));
  EXPECT_EQ(LabelledPixels(split), cv::countNonZero(valid));
  EXPECT_EQ(split.labels.at<int>(31, 62), split.labels.at<int>(35, 35));
  EXPECT_EQ(split.labels.at<int>(31, 78), split.labels.at<int>(35, 105));
  // A bridge as wide as the neck test (9 px) is no neck.
  valid(cv::Rect(60, 26, 20, 12)).setTo(255);
  const clusters::DepthRegions wide =
      clusters::SegmentDepthRegions(depth, valid, cv::Mat(), options);
  EXPECT_EQ(wide.labels.at<int>(35, 35), wide.labels.at<int>(35, 105));
}

TEST(DepthClusterRegions, SilhouetteKeypointTakesTheNearerRegion) {
  const cv::Mat depth = RoofWithBlock(0.0F, 1);
  const cv::Mat valid(depth.size(), CV_8UC1, cv::Scalar(255));
  const clusters::DepthEdgeMap edges =
      clusters::DepthEdges(depth, valid, clusters::DepthEdgeOptions{});
  const clusters::DepthRegions r = clusters::SegmentDepthRegions(depth, valid, edges.edges, {});
  // The block's corner at (150, 80) sits on the edge; with the block's depth it takes the block.
  EXPECT_EQ(clusters::RegionAt(r, depth, {150.0F, 80.0F}, 0.6F, 3), r.labels.at<int>(100, 175));
  EXPECT_EQ(clusters::RegionAt(r, depth, {-3.0F, 5.0F}, 1.0F, 3), 0);  // outside the image
}

// ---- clustering on synthetic frames ------------------------------------------------------------

TEST(DepthClusters, NeverSpanTwoObjectsSeparatedByADepthStep) {
  const synthetic::SimulatedFrame simulated = TwoBoxFrame();
  const Frame& frame = simulated.frame;
  const FrameTruth& truth = simulated.truth;
  DepthClusterOptions options;
  const Detected d = DetectFeatures(frame, options);
  ClusteringReport report;
  const std::vector<LandmarkCluster> clusters =
      ClusterLandmarks(frame, d.depth, d.intensity, options, &report);
  ExpectReportAddsUp(report, clusters, d);
  std::printf(
      "two boxes: %d depth keypoints (%d background), %d intensity; %d clusters, kept %d dropped "
      "%d\n",
      report.depth_keypoints, report.background_removed, static_cast<int>(d.intensity.size()),
      report.clusters, report.keypoints_kept, report.keypoints_dropped);
  std::set<int> objects_with_landmarks;
  for (const LandmarkCluster& c : clusters) {
    const std::set<int> members = MemberObjects(truth, c, d.depth);
    const std::set<int> keypoints = KeypointObjects(truth, c, d.intensity);
    // Zero tolerance: the objects are bounded by depth steps of 0.5 m and more. A cluster may have
    // no depth keypoint of its own (a face, or a part of one split off at a neck, whose depth
    // keypoints sit on the silhouette: region_requires_depth_members is off).
    EXPECT_LE(members.size(), 1U) << "cluster " << c.id << " has members on " << members.size()
                                  << " objects";
    EXPECT_EQ(keypoints.size(), 1U)
        << "cluster " << c.id << " has keypoints on " << keypoints.size() << " objects";
    if (keypoints.size() == 1) objects_with_landmarks.insert(*keypoints.begin());
    EXPECT_GE(static_cast<int>(c.keypoints.size()), options.min_cluster_keypoints);
  }
  EXPECT_TRUE(objects_with_landmarks.count(2) == 1 && objects_with_landmarks.count(3) == 1)
      << "both boxes give a landmark";
  // The wall fills most of the view: it is the support plane, i.e. background.
  EXPECT_EQ(objects_with_landmarks.count(1), 0U);

  // With the foreground mask computed by the caller (once for several steps): the same clusters.
  const cv::Mat foreground = DepthForegroundMask(frame, options);
  const std::vector<LandmarkCluster> again =
      ClusterLandmarks(frame, d.depth, d.intensity, options, nullptr, foreground);
  ASSERT_EQ(again.size(), clusters.size());
  for (std::size_t c = 0; c < clusters.size(); ++c)
    EXPECT_EQ(again[c].keypoints, clusters[c].keypoints);
  EXPECT_EQ(cv::norm(ForegroundDepthGrey(frame, foreground), ForegroundDepthGrey(frame, options),
                     cv::NORM_INF),
            0.0);
  const cv::Mat wrong_size(10, 10, CV_8UC1, cv::Scalar(255));
  EXPECT_THROW(ClusterLandmarks(frame, d.depth, d.intensity, options, nullptr, wrong_size),
               InputError);
  EXPECT_THROW(ForegroundDepthGrey(frame, wrong_size), InputError);
  EXPECT_THROW(ForegroundDepthGrey(frame, cv::Mat(foreground.size(), CV_32FC1)), InputError);
}

TEST(DepthClusters, RegionsWithFewKeypointsAreWeakClustersNotLandmarks) {
  synthetic::TrajectoryOptions to;
  to.frames = 300;
  const synthetic::SimulatedFrame simulated =
      RenderFrame(RubbleScene(), synthetic::LoopTrajectory(6.0, to)[40].T_world_body,
                  synthetic::SensorModel::kKinect);
  const Frame& frame = simulated.frame;
  const DepthClusterOptions options;
  const Detected d = DetectFeatures(frame, options);
  ClusteringReport report;
  const std::vector<LandmarkCluster> clusters =
      ClusterLandmarks(frame, d.depth, d.intensity, options, &report);
  ExpectReportAddsUp(report, clusters, d);
  int weak = 0;
  for (const LandmarkCluster& c : clusters) {
    const int n = static_cast<int>(c.keypoints.size());
    if (c.weak) {
      ++weak;
      EXPECT_GE(n, options.min_weak_cluster_keypoints);
      EXPECT_LT(n, options.min_cluster_keypoints);
    } else {
      EXPECT_GE(n, options.min_cluster_keypoints);
    }
  }
  EXPECT_GT(weak, 0) << "the rubble has small regions";
  EXPECT_EQ(report.weak_clusters, weak);
  EXPECT_EQ(LandmarkCount(clusters), static_cast<int>(clusters.size()) - weak);
  // Without weak clusters: the same landmarks, in the same order.
  DepthClusterOptions landmarks_only = options;
  landmarks_only.min_weak_cluster_keypoints = 0;
  const std::vector<LandmarkCluster> landmarks =
      ClusterLandmarks(frame, d.depth, d.intensity, landmarks_only);
  ASSERT_EQ(static_cast<int>(landmarks.size()), LandmarkCount(clusters));
  std::size_t next = 0;
  for (const LandmarkCluster& c : clusters) {
    if (c.weak) continue;
    EXPECT_FALSE(landmarks[next].weak);
    EXPECT_EQ(landmarks[next++].keypoints, c.keypoints);
  }
  landmarks_only.min_weak_cluster_keypoints = -1;
  EXPECT_THROW(ClusterLandmarks(frame, d.depth, d.intensity, landmarks_only), InputError);
}

TEST(DepthClusters, LandmarkGeometryMatchesItsKeypoints) {
  const synthetic::SimulatedFrame simulated = TwoBoxFrame();
  const Frame& frame = simulated.frame;
  const Detected d = DetectFeatures(frame);
  const std::vector<LandmarkCluster> clusters = ClusterLandmarks(frame, d.depth, d.intensity);
  ASSERT_FALSE(clusters.empty());
  for (const LandmarkCluster& c : clusters) {
    ASSERT_GE(c.boundary.size(), 3U);
    // Every landmark keypoint lies inside (or on) the boundary; the centroid is the keypoints'
    // mean.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int k : c.keypoints) {
      const Keypoint& kp = d.intensity.keypoints[k];
      EXPECT_GE(cv::pointPolygonTest(c.boundary, cv::Point2f(kp.pixel.x(), kp.pixel.y()), true),
                -1e-3);
      ASSERT_TRUE(kp.has_depth);
      mean += kp.point_camera;
    }
    mean /= static_cast<double>(c.keypoints.size());
    EXPECT_LT((mean - c.centroid_camera).norm(), 1e-9);
    EXPECT_GT(c.centroid_camera.z(), 0.9);
    EXPECT_LT(c.centroid_camera.z(), 2.2);  // on a box, not on the wall at 3 m
    EXPECT_TRUE((c.extent.array() >= 0.0).all());
    EXPECT_LT(c.extent.maxCoeff(), 0.6);  // within one box (the larger is 0.5 m)
  }
}

TEST(DepthClusters, MembersHaveMinConnectionsAndReportAddsUp) {
  const synthetic::SimulatedFrame simulated = TwoBoxFrame();
  const Frame& frame = simulated.frame;
  const Detected d = DetectFeatures(frame);
  const DepthView view = ViewOf(frame);
  for (int min_connections : {2, 3}) {
    DepthClusterOptions options;
    options.connectivity = ClusterConnectivity::kSegments;  // the contract of the segment test
    options.min_connections = min_connections;
    ClusteringReport report;
    const std::vector<LandmarkCluster> clusters =
        ClusterLandmarks(frame, d.depth, d.intensity, options, &report);
    ExpectReportAddsUp(report, clusters, d);
    // Public output: every member reaches at least min_connections other members of its cluster
    // (at other pixels) along depth-continuous segments; its links are among those.
    for (const LandmarkCluster& c : clusters)
      for (int m : c.depth_members) {
        Eigen::Vector2f a;
        const float za = clusters::DepthUnder(view, d.depth.keypoints[m].pixel, &a);
        std::set<std::pair<float, float>> reached;
        for (int o : c.depth_members) {
          Eigen::Vector2f b;
          const float zb = clusters::DepthUnder(view, d.depth.keypoints[o].pixel, &b);
          if ((a - b).norm() > DepthClusterOptions{}.merge_radius_px &&
              CheckSegment(view, a, za, b, zb, {}).Linked())
            reached.insert({b.x(), b.y()});
        }
        EXPECT_GE(static_cast<int>(reached.size()), min_connections)
            << "member " << m << " of cluster " << c.id;
      }
  }
  // The link graph itself: every clustered node has >= min_connections links, all inside its
  // cluster and mutual.
  std::vector<clusters::DepthNode> nodes;
  for (std::size_t k = 0; k < d.depth.size(); ++k) {
    Eigen::Vector2f at;
    const float z = clusters::DepthUnder(view, d.depth.keypoints[k].pixel, &at);
    if (z > 0.0F) nodes.push_back({static_cast<int>(k), at, z, {}});
  }
  nodes = clusters::MergeCloseNodes(nodes, 4.0F, 0.01F);
  const clusters::LinkGraph graph =
      clusters::LinkDepthKeypoints(nodes, view, clusters::LinkOptions{});
  ASSERT_FALSE(graph.clusters.empty());
  for (const std::vector<int>& cluster : graph.clusters)
    for (int i : cluster) {
      EXPECT_GE(graph.links[i].size(), 2U);
      for (int j : graph.links[i]) {
        EXPECT_TRUE(std::binary_search(cluster.begin(), cluster.end(), j));
        EXPECT_TRUE(std::binary_search(graph.links[j].begin(), graph.links[j].end(), i))
            << "links are mutual";
      }
    }
  std::printf("link graph: %zu nodes, %d segments tested, %d continuous, %d pruned, %zu clusters\n",
              nodes.size(), graph.segments_tested, graph.segments_linked, graph.pruned,
              graph.clusters.size());
}

TEST(DepthClusters, BackgroundSubtractionRemovesKeypointsBeyondMaxDepth) {
  // The wall at 3 m is background once the working range ends at 2.5 m (the support plane is left
  // out here, to see the range rule alone).
  const synthetic::SimulatedFrame simulated = TwoBoxFrame();
  const Frame& frame = simulated.frame;
  const FrameTruth& truth = simulated.truth;
  DepthClusterOptions detection;
  detection.remove_support_plane = false;
  const Detected d = DetectFeatures(frame, detection);  // over 0.3-4 m: the wall has keypoints
  DepthClusterOptions options = detection;
  options.max_depth_m = 2.5F;
  DepthView all;
  all.depth = frame.depth;
  int beyond = 0;
  for (const Keypoint& kp : d.depth.keypoints) {
    const float z = clusters::DepthUnder(all, kp.pixel);
    if (!(z >= options.min_depth_m && z <= options.max_depth_m)) ++beyond;
  }
  ASSERT_GT(beyond, 10) << "the test needs depth keypoints on the wall";
  ClusteringReport report;
  const std::vector<LandmarkCluster> clusters =
      ClusterLandmarks(frame, d.depth, d.intensity, options, &report);
  EXPECT_EQ(report.background_removed, beyond);
  ExpectReportAddsUp(report, clusters, d);
  ASSERT_FALSE(clusters.empty());
  for (const LandmarkCluster& c : clusters) {
    for (int m : c.depth_members)
      EXPECT_LE(clusters::DepthUnder(all, d.depth.keypoints[m].pixel), 2.5F);
    for (int k : c.keypoints)
      EXPECT_NE(ObjectAt(truth, d.intensity.keypoints[k].pixel), 1) << "wall keypoint kept";
  }
  // The mask: nothing of the wall, all of the boxes; the grey image paints the wall far (white)
  // and the nearer box darker than the farther one.
  const cv::Mat foreground = DepthForegroundMask(frame, options);
  EXPECT_EQ(cv::countNonZero(foreground & (truth.object_ids == 1)), 0);
  EXPECT_EQ(cv::countNonZero(foreground & (truth.object_ids > 1)),
            cv::countNonZero(truth.object_ids > 1));
  const cv::Mat grey = ForegroundDepthGrey(frame, options);
  EXPECT_EQ(cv::countNonZero((grey == 255) & (truth.object_ids == 1)),
            cv::countNonZero(truth.object_ids == 1));
  EXPECT_LT(cv::mean(grey, truth.object_ids == 2)[0], cv::mean(grey, truth.object_ids == 3)[0]);
}

TEST(DepthClusters, SupportPlaneIsBackground) {
  // Boxes standing on a floor, seen from above: the floor is in the working range and touches every
  // box; removed as the support plane, it leaves the boxes bounded by background.
  const synthetic::SimulatedFrame simulated = RenderFrame(
      BoxesOnFloorScene(), synthetic::LookPose({0.0, 0.0, 1.0}, 0.0, 50.0 * M_PI / 180.0));
  const Frame& frame = simulated.frame;
  const FrameTruth& truth = simulated.truth;
  const cv::Mat floor = truth.object_ids == 1, boxes = truth.object_ids > 1;
  ASSERT_GT(cv::countNonZero(floor), 100000);
  const cv::Mat foreground = DepthForegroundMask(frame);
  EXPECT_LT(cv::countNonZero(foreground & floor), cv::countNonZero(floor) / 100)
      << "floor left in the foreground";
  EXPECT_GT(cv::countNonZero(foreground & boxes), cv::countNonZero(boxes) * 95 / 100)
      << "boxes removed";

  const Detected d = DetectFeatures(frame);
  ClusteringReport report;
  const std::vector<LandmarkCluster> clusters =
      ClusterLandmarks(frame, d.depth, d.intensity, {}, &report);
  ExpectReportAddsUp(report, clusters, d);
  std::printf("boxes on a floor: %d clusters, kept %d dropped %d\n", report.clusters,
              report.keypoints_kept, report.keypoints_dropped);
  ASSERT_GE(clusters.size(), 2U);
  for (const LandmarkCluster& c : clusters) {
    const std::set<int> ids = KeypointObjects(truth, c, d.intensity);
    EXPECT_EQ(ids.size(), 1U) << "cluster " << c.id;
    EXPECT_EQ(ids.count(1), 0U) << "floor keypoints in cluster " << c.id;
  }
  // Without the plane rule the floor links the boxes' bases together.
  DepthClusterOptions keep_floor;
  keep_floor.remove_support_plane = false;
  EXPECT_GT(cv::countNonZero(DepthForegroundMask(frame, keep_floor) & floor),
            cv::countNonZero(floor) * 9 / 10);
}

TEST(DepthClusters, SupportPlaneIsTheFloorNotALargerSlabFace) {
  // A slab leaning back in front of the camera fills more of the view than the floor around it:
  // the largest plane is the slab's face, but the floor shows behind it, so the support plane is
  // the floor (DepthClusterOptions::support_plane_max_behind_fraction).
  const synthetic::Scene scene = synthetic::ParseSceneJson(R"({
    "primitives": [
      {"kind": "box", "role": "floor", "object_id": 1, "position": [0, 0, -0.05], "size": [8, 8, 0.1]},
      {"kind": "box", "object_id": 2, "position": [1.1, 0.0, 0.5], "rotation_vector": [0, 0.2, 0],
       "size": [0.05, 1.0, 1.0]}
    ]})",
                                                           "slab_on_floor");
  const synthetic::SimulatedFrame simulated =
      RenderFrame(scene, synthetic::LookPose({0.0, 0.0, 1.0}, 0.0, 30.0 * M_PI / 180.0));
  const Frame& frame = simulated.frame;
  const FrameTruth& truth = simulated.truth;
  const cv::Mat floor = truth.object_ids == 1, slab = truth.object_ids == 2;
  ASSERT_GT(cv::countNonZero(slab), cv::countNonZero(floor))
      << "the slab must be the largest plane";
  ASSERT_GT(cv::countNonZero(floor), 20000);
  const cv::Mat foreground = DepthForegroundMask(frame);
  EXPECT_LT(cv::countNonZero(foreground & floor), cv::countNonZero(floor) / 50)
      << "floor left in the foreground";
  EXPECT_GT(cv::countNonZero(foreground & slab), cv::countNonZero(slab) * 95 / 100)
      << "slab removed";
  // Without the test the slab's face is taken for the support plane.
  DepthClusterOptions largest_plane;
  largest_plane.support_plane_max_behind_fraction = 1.0F;
  const cv::Mat old_foreground = DepthForegroundMask(frame, largest_plane);
  EXPECT_LT(cv::countNonZero(old_foreground & slab), cv::countNonZero(slab) / 10);
  EXPECT_GT(cv::countNonZero(old_foreground & floor), cv::countNonZero(floor) / 2);
  DepthClusterOptions bad;
  bad.support_plane_max_behind_fraction = 1.5F;
  EXPECT_THROW(DepthForegroundMask(frame, bad), InputError);
}

TEST(DepthClusters, ABoxIsOneClusterAcrossItsConvexEdges) {
  // The boxes on the floor seen from above show their tops and one or two sides each; the edges
  // between the faces of a box are convex: with region_crease_concave_only they do not bound
  // regions. Truth: the object ids. Each box is one cluster, pure; cut at every crease, the faces
  // are separate regions and the faces without depth keypoints of their own lose their keypoints.
  for (synthetic::SensorModel model :
       {synthetic::SensorModel::kNone, synthetic::SensorModel::kKinect}) {
    const synthetic::SimulatedFrame simulated = RenderFrame(
        BoxesOnFloorScene(), synthetic::LookPose({0.0, 0.0, 1.0}, 0.0, 50.0 * M_PI / 180.0), model);
    const Frame& frame = simulated.frame;
    const FrameTruth& truth = simulated.truth;
    const Detected d = DetectFeatures(frame);
    // box -> (clusters whose keypoints are mostly on it, keypoints in them)
    auto per_box = [&](const DepthClusterOptions& options) {
      std::map<int, std::pair<int, int>> count;
      for (const LandmarkCluster& c : ClusterLandmarks(frame, d.depth, d.intensity, options)) {
        std::map<int, int> on;
        for (int k : c.keypoints)
          ++on[ObjectAt(truth, d.intensity.keypoints[static_cast<std::size_t>(k)].pixel)];
        EXPECT_EQ(on.size(), 1U) << "cluster " << c.id << " spans " << on.size() << " objects";
        const int box = std::max_element(on.begin(), on.end(), [](auto& a, auto& b) {
                          return a.second < b.second;
                        })->first;
        ++count[box].first;
        count[box].second += static_cast<int>(c.keypoints.size());
      }
      return count;
    };
    DepthClusterOptions concave_only;
    concave_only.region_crease_concave_only = true;
    std::map<int, std::pair<int, int>> concave = per_box(concave_only);
    DepthClusterOptions every_crease;  // the default
    std::map<int, std::pair<int, int>> all = per_box(every_crease);
    int kept_concave = 0, kept_all = 0;
    for (int box = 2; box <= 4; ++box) {
      std::printf(
          "%s box %d: %d cluster(s), %d keypoints; every crease: %d cluster(s), %d keypoints\n",
          synthetic::ToString(model), box, concave[box].first, concave[box].second, all[box].first,
          all[box].second);
      // At most one cluster per box (box 4 on exact depth has none either way: too few depth
      // keypoints).
      EXPECT_LE(concave[box].first, 1) << "box " << box;
      EXPECT_GE(concave[box].second, all[box].second) << "box " << box;
      kept_concave += concave[box].second;
      kept_all += all[box].second;
    }
    EXPECT_GT(kept_concave, kept_all);
  }
}

// ---- bad input
// -----------------------------------------------------------------------------------

std::string ErrorOf(const Frame& frame, const FeatureSet& depth, const FeatureSet& intensity,
                    const DepthClusterOptions& options = {}) {
  try {
    ClusterLandmarks(frame, depth, intensity, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Frame SmallFrame() {
  Frame frame;
  frame.image = cv::Mat(40, 60, CV_8UC1, cv::Scalar(100));
  frame.depth = cv::Mat(40, 60, CV_32FC1, cv::Scalar(1.0F));
  return frame;
}

FeatureSet KeypointsAt(const std::vector<Eigen::Vector2f>& pixels) {
  FeatureSet set;
  for (const Eigen::Vector2f& p : pixels) {
    Keypoint kp;
    kp.pixel = p;
    set.keypoints.push_back(kp);
  }
  return set;
}

TEST(DepthClusterInput, BadInputThrowsWithAMessageNamingTheProblem) {
  const FeatureSet none;
  EXPECT_NE(ErrorOf(Frame{}, none, none).find("no image"), std::string::npos);
  Frame wrong_type = SmallFrame();
  wrong_type.depth = cv::Mat(40, 60, CV_16UC1, cv::Scalar(1000));
  EXPECT_NE(ErrorOf(wrong_type, none, none).find("CV_32FC1"), std::string::npos);
  Frame wrong_size = SmallFrame();
  wrong_size.depth = cv::Mat(20, 30, CV_32FC1, cv::Scalar(1.0F));
  EXPECT_NE(ErrorOf(wrong_size, none, none).find("depth is 30x20 but the image is 60x40"),
            std::string::npos);
  Frame wrong_mask = SmallFrame();
  wrong_mask.valid = cv::Mat(40, 61, CV_8UC1, cv::Scalar(255));
  EXPECT_NE(ErrorOf(wrong_mask, none, none).find("validity mask"), std::string::npos);
  // Keypoints from another image, descriptors that do not match the keypoints.
  const FeatureSet outside = KeypointsAt({{10, 10}, {70, 10}});
  EXPECT_NE(ErrorOf(SmallFrame(), outside, none).find("depth keypoint 1"), std::string::npos);
  EXPECT_NE(ErrorOf(SmallFrame(), none, outside).find("intensity keypoint 1"), std::string::npos);
  FeatureSet rows = KeypointsAt({{10, 10}, {20, 10}});
  rows.descriptors = cv::Mat(3, 128, CV_32F, cv::Scalar(0));
  EXPECT_NE(ErrorOf(SmallFrame(), rows, none).find("2 keypoints but 3 descriptor rows"),
            std::string::npos);
  DepthClusterOptions bad_range;
  bad_range.min_depth_m = 5.0F;
  EXPECT_NE(ErrorOf(SmallFrame(), none, none, bad_range).find("min_depth_m"), std::string::npos);
  DepthClusterOptions bad_window;
  bad_window.window_initial_px = 1000.0F;
  EXPECT_NE(ErrorOf(SmallFrame(), none, none, bad_window).find("window_initial_px"),
            std::string::npos);
  EXPECT_THROW(DepthForegroundMask(wrong_type), InputError);
}

TEST(DepthClusterInput, NoDepthGivesNoClustersAndAFullReport) {
  const FeatureSet depth = KeypointsAt({{10, 10}, {20, 10}, {15, 20}, {30, 30}});
  const FeatureSet intensity = KeypointsAt({{12, 12}, {18, 14}, {40, 30}});
  for (bool empty_depth : {true, false}) {
    Frame frame = SmallFrame();
    if (empty_depth)
      frame.depth.release();
    else
      frame.depth.setTo(0.0F);  // all invalid
    ClusteringReport report;
    EXPECT_TRUE(ClusterLandmarks(frame, depth, intensity, {}, &report).empty());
    EXPECT_EQ(report.depth_keypoints, 4);
    EXPECT_EQ(report.background_removed, 4);
    EXPECT_EQ(report.clusters, 0);
    EXPECT_EQ(report.linked, 0);
    EXPECT_EQ(report.keypoints_kept, 0);
    EXPECT_EQ(report.keypoints_dropped, 3);
    EXPECT_EQ(cv::countNonZero(DepthForegroundMask(frame)), 0);
    EXPECT_EQ(cv::countNonZero(ForegroundDepthGrey(frame) != 255), 0);
  }
  // NaN depth is invalid too.
  Frame nan_frame = SmallFrame();
  nan_frame.depth.setTo(std::nanf(""));
  EXPECT_TRUE(ClusterLandmarks(nan_frame, depth, intensity).empty());
}

TEST(DepthClusterInput, HandPlacedKeypointsOnTwoPlanes) {
  // Left half at 1.0 m, right half at 2.0 m; a triangle of depth keypoints on each side and
  // intensity keypoints among them: two clusters, none across the step. (Either half could pass
  // for a support plane, so the plane rule is off.)
  Frame frame;
  frame.image = cv::Mat(120, 200, CV_8UC1, cv::Scalar(100));
  frame.depth = cv::Mat(120, 200, CV_32FC1, cv::Scalar(1.0F));
  frame.depth.colRange(100, 200).setTo(2.0F);
  const FeatureSet depth =
      KeypointsAt({{20, 20}, {70, 20}, {45, 70}, {120, 20}, {170, 20}, {145, 70}});
  const FeatureSet intensity =
      KeypointsAt({{45, 35}, {40, 45}, {50, 50}, {145, 35}, {140, 45}, {150, 50}, {100, 110}});
  DepthClusterOptions options;
  options.remove_support_plane = false;
  options.min_cluster_keypoints = 3;  // three intensity keypoints a cluster (the seed's minimum)
  ClusteringReport report;
  const std::vector<LandmarkCluster> clusters =
      ClusterLandmarks(frame, depth, intensity, options, &report);
  ASSERT_EQ(clusters.size(), 2U);
  EXPECT_EQ(clusters[0].depth_members, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(clusters[1].depth_members, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(clusters[0].keypoints, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(clusters[1].keypoints, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(report.keypoints_kept, 6);
  EXPECT_EQ(report.keypoints_dropped, 1);
  EXPECT_NEAR(clusters[1].centroid_camera.z(), 2.0, 1e-6);
}

// ---- the rubble scene
// ------------------------------------------------------------------------------

struct RubbleStats {
  int frames = 0;
  int intensity = 0;
  int clusters = 0;
  int pure = 0;             // every landmark keypoint on one object (at its rounded pixel)
  int pure_within_2px = 0;  // one object within 2 px of every landmark keypoint
  int kept = 0;
  int dropped = 0;
  int on_majority = 0;     // landmark keypoints on their cluster's most frequent object
  std::vector<double> ms;  // ClusterLandmarks per frame

  void Add(const FrameTruth& truth, const Detected& d,
           const std::vector<LandmarkCluster>& landmarks, const ClusteringReport& report,
           double milliseconds) {
    ++frames;
    intensity += static_cast<int>(d.intensity.size());
    clusters += report.clusters;
    kept += report.keypoints_kept;
    dropped += report.keypoints_dropped;
    ms.push_back(milliseconds);
    for (const LandmarkCluster& c : landmarks) {
      std::map<int, int> count, near;
      for (int k : c.keypoints) {
        ++count[ObjectAt(truth, d.intensity.keypoints[k].pixel)];
        for (int id : ObjectsNear(truth, d.intensity.keypoints[k].pixel, 2)) ++near[id];
      }
      pure += count.size() == 1 ? 1 : 0;
      int most = 0;
      for (const auto& [id, n] : count) most = std::max(most, n);
      on_majority += most;
      bool shared = false;
      for (const auto& [id, n] : near) shared = shared || n == static_cast<int>(c.keypoints.size());
      pure_within_2px += shared ? 1 : 0;
    }
  }
  double KeptOnMainObject() const {
    return kept > 0 ? static_cast<double>(on_majority) / kept : 0.0;
  }
  double Purity() const { return clusters > 0 ? static_cast<double>(pure) / clusters : 0.0; }
  double PurityWithin2px() const {
    return clusters > 0 ? static_cast<double>(pure_within_2px) / clusters : 0.0;
  }
  double MedianMs() {
    std::sort(ms.begin(), ms.end());
    return ms.empty() ? 0.0 : ms[ms.size() / 2];
  }
  void Print(const char* name) {
    std::printf(
        "%s: %d frames 640x480, %d clusters (%.1f per frame), purity %.3f (%d/%d), within 2 px "
        "%.3f, "
        "keypoints on their cluster's main object %.3f; kept %d dropped %d of %d; "
        "ClusterLandmarks median %.1f ms per frame\n",
        name, frames, clusters, static_cast<double>(clusters) / std::max(frames, 1), Purity(), pure,
        clusters, PurityWithin2px(), kept > 0 ? static_cast<double>(on_majority) / kept : 0.0, kept,
        dropped, intensity, MedianMs());
  }
};

RubbleStats RunRubble(const Trajectory& poses, synthetic::SensorModel model,
                      const DepthClusterOptions& options = {}) {
  RubbleStats stats;
  for (const StampedPose& pose : poses) {
    const synthetic::SimulatedFrame simulated =
        RenderFrame(RubbleScene(), pose.T_world_body, model);
    const Frame& frame = simulated.frame;
    const FrameTruth& truth = simulated.truth;
    const Detected d = DetectFeatures(frame);
    ClusteringReport report;
    const auto start = std::chrono::steady_clock::now();
    const std::vector<LandmarkCluster> landmarks =
        ClusterLandmarks(frame, d.depth, d.intensity, options, &report);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ExpectReportAddsUp(report, landmarks, d);
    stats.Add(truth, d, landmarks, report, ms);
  }
  return stats;
}

// Eight views round the default rubble scene (the loop trajectory every 30 frames: camera 1.05 m
// high looking down 65 degrees at the rubble band), with exact depth. A cluster is pure when all
// its keypoints lie on one object. Strictly, at their rounded pixel; the keypoints whose pixel is
// on a neighbouring object sit on the contact line of two touching objects (a keypoint's position
// is good to a pixel or two, and its descriptor spans both), so purity is also counted with one
// object within 2 px of every keypoint.
//
// kSegments (the segment test of Eqs. 4-7 for every link) keeps small, pure clusters: the 0.9 bar
// is asserted on it. kRegions (the default) trades purity for recall: a region is a whole
// depth-continuous surface, so debris lying on a box with a step below the region's step limit
// joins the box's cluster, and one stray keypoint makes a cluster of 40 impure. Measured here:
// purity 0.53 / 0.67 (exact / Kinect), 0.91 / 0.88 of the keypoints on their cluster's main
// object; on the synthetic sequences it raises cluster recall from 25-41 % to 50-76 % with
// matching precision 87-99 % (bench/cluster_recall_bench.cpp). Asserted as a regression guard:
// the share of keypoints on the main object, and the cluster count.
TEST(DepthClusters, RubbleScenePurity) {
  synthetic::TrajectoryOptions options;
  options.frames = 240;
  const Trajectory loop = synthetic::LoopTrajectory(6.0, options);
  Trajectory views;
  for (std::size_t i = 0; i < loop.size(); i += 30) views.push_back(loop[i]);
  DepthClusterOptions segments;
  segments.connectivity = ClusterConnectivity::kSegments;
  segments.min_cluster_keypoints = 3;  // the seed's minimum, as these figures were measured
  RubbleStats exact = RunRubble(views, synthetic::SensorModel::kNone, segments);
  exact.Print("rubble, exact depth, segments");
  EXPECT_GE(exact.clusters, 4 * exact.frames);
  EXPECT_GE(exact.PurityWithin2px(), 0.9);
  EXPECT_GE(exact.Purity(), 0.85);
  // The Kinect model's noise, quantisation and holes at edges cost some purity (reported, and
  // guarded against regressions).
  RubbleStats kinect = RunRubble(views, synthetic::SensorModel::kKinect, segments);
  kinect.Print("rubble, kinect depth, segments");
  EXPECT_GE(kinect.clusters, 4 * kinect.frames);
  EXPECT_GE(kinect.PurityWithin2px(), 0.85);
  EXPECT_GE(kinect.Purity(), 0.75);
  for (synthetic::SensorModel model :
       {synthetic::SensorModel::kNone, synthetic::SensorModel::kKinect}) {
    RubbleStats regions = RunRubble(views, model);
    regions.Print(model == synthetic::SensorModel::kNone ? "rubble, exact depth, regions"
                                                         : "rubble, kinect depth, regions");
    EXPECT_GE(regions.clusters, 6 * regions.frames);
    EXPECT_GE(regions.KeptOnMainObject(), 0.85);
  }
}

TEST(DepthClusters, RubbleTraverseFirstFrameHasClusters) {
  // The first frame of the default traverse (the harder view: debris heaps against the big boxes).
  // The clustering's time per frame is measured by bench/ (docs/benchmarks.md, stage timings).
  synthetic::TrajectoryOptions options;
  options.frames = 1;
  RubbleStats stats =
      RunRubble(synthetic::TraverseTrajectory(6.0, options), synthetic::SensorModel::kNone);
  stats.Print("rubble traverse frame 0, exact depth");
  EXPECT_GE(stats.clusters, 3);
}

}  // namespace
}  // namespace cairn
