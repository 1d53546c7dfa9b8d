// Over 400 lines: option checks and both cluster methods share the depth helpers.
// Landmark clusters from depth keypoints (seed 000 Sect. 3.2.1 and 3.2.2). The steps are described
// in depth_clusters.h: foreground.cpp holds step 1 on pixels, depth_edges.cpp step 2,
// segment_check.cpp the segment test of step 4 (Eqs. 4-7) and link_graph.cpp steps 3-4 with the
// membership rule; this file checks the input and does the 2D analysis of Sect. 3.2.2.
#include "cairn/frontend/depth_clusters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "cairn/graph/error.h"
#include "depth_edges.h"
#include "depth_regions.h"
#include "foreground.h"
#include "link_graph.h"
#include "segment_check.h"

namespace cairn {
namespace {

using clusters::DepthNode;
using clusters::DepthView;

std::string SizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

[[noreturn]] void Fail(const std::string& message) {
  throw InputError("depth clustering: " + message);
}

void CheckSegmentOptions(const SegmentTestOptions& o) {
  if (!(o.sample_spacing_px > 0.0F)) Fail("options: segment.sample_spacing_px must be > 0");
  if (o.endpoint_margin_px < 0.0F) Fail("options: segment.endpoint_margin_px must be >= 0");
  if (!(o.crossing_angle_deg >= 0.0F && o.crossing_angle_deg <= 90.0F))
    Fail("options: segment.crossing_angle_deg must be in [0, 90]");
  if (o.depth_threshold_m < 0.0F || o.depth_threshold_relative < 0.0F ||
      o.step_threshold_m < 0.0F || o.step_threshold_relative < 0.0F ||
      o.max_missing_fraction < 0.0F || o.rms_threshold_m < 0.0F || o.rms_threshold_relative < 0.0F)
    Fail("options: segment depth and step thresholds and max_missing_fraction must be >= 0");
  if (o.min_violation_run < 1) Fail("options: segment.min_violation_run must be >= 1");
}

void CheckOptions(const DepthClusterOptions& o) {
  if (!(o.min_depth_m >= 0.0F && o.min_depth_m < o.max_depth_m))
    Fail("options: need 0 <= min_depth_m < max_depth_m (got " + std::to_string(o.min_depth_m) +
         ", " + std::to_string(o.max_depth_m) + ")");
  if (!(o.deriche_alpha > 0.0) || !(o.deriche_omega > 0.0))
    Fail("options: deriche_alpha and deriche_omega must be > 0");
  if (!(o.edge_low_step_m > 0.0F && o.edge_low_step_m <= o.edge_high_step_m))
    Fail("options: need 0 < edge_low_step_m <= edge_high_step_m");
  if (!(o.window_initial_px > 0.0F && o.window_step_px > 0.0F &&
        o.window_initial_px <= o.window_max_px))
    Fail(
        "options: need window_initial_px > 0, window_step_px > 0, window_initial_px <= "
        "window_max_px");
  if (o.links_per_keypoint < 1) Fail("options: links_per_keypoint must be >= 1");
  CheckSegmentOptions(o.segment);
  if (o.support_plane_distance_m < 0.0F || o.support_plane_distance_relative < 0.0F ||
      !(o.support_plane_min_fraction > 0.0F && o.support_plane_min_fraction <= 1.0F) ||
      !(o.support_plane_max_behind_fraction >= 0.0F && o.support_plane_max_behind_fraction <= 1.0F))
    Fail(
        "options: support plane distances must be >= 0, support_plane_min_fraction in (0, 1] and "
        "support_plane_max_behind_fraction in [0, 1]");
  if (o.merge_radius_px < 0.0F) Fail("options: merge_radius_px must be >= 0");
  if (o.min_connections < 0) Fail("options: min_connections must be >= 0");
  if (o.min_cluster_members < 1) Fail("options: min_cluster_members must be >= 1");
  if (o.keypoint_clearance_px < 0) Fail("options: keypoint_clearance_px must be >= 0");
  if (o.assignment_neighbours < 1) Fail("options: assignment_neighbours must be >= 1");
  if (o.min_cluster_keypoints < 1) Fail("options: min_cluster_keypoints must be >= 1");
  if (o.min_weak_cluster_keypoints < 0) Fail("options: min_weak_cluster_keypoints must be >= 0");
  if (o.region_step_m < 0.0F || o.region_step_per_m2 < 0.0F || o.region_search_px < 0)
    Fail("options: region_step_m, region_step_per_m2 and region_search_px must be >= 0");
  if (o.region_min_area_px < 1) Fail("options: region_min_area_px must be >= 1");
  if (o.region_neck_px < 0) Fail("options: region_neck_px must be >= 0");
  if (o.region_crease_threshold < 0.0F || !(o.region_crease_sigma_px > 0.0))
    Fail("options: need region_crease_threshold >= 0 and region_crease_sigma_px > 0");
}

void CheckFeatures(const FeatureSet& features, const char* name, const cv::Mat& image) {
  if (!features.descriptors.empty() &&
      features.descriptors.rows != static_cast<int>(features.size()))
    Fail(std::string(name) + " features: " + std::to_string(features.size()) + " keypoints but " +
         std::to_string(features.descriptors.rows) + " descriptor rows");
  for (std::size_t k = 0; k < features.size(); ++k) {
    const Eigen::Vector2f& p = features.keypoints[k].pixel;
    // OpenCV's convention: pixel centres at integers, the image spans [-0.5, size - 0.5).
    if (!(p.x() >= -0.5F && p.y() >= -0.5F && p.x() < static_cast<float>(image.cols) - 0.5F &&
          p.y() < static_cast<float>(image.rows) - 0.5F))
      Fail(std::string(name) + " keypoint " + std::to_string(k) + " at (" + std::to_string(p.x()) +
           ", " + std::to_string(p.y()) + ") is outside the " + SizeText(image) + " image");
  }
}

void CheckInputs(const Frame& frame, const FeatureSet& depth_features,
                 const FeatureSet& intensity_features) {
  if (frame.image.empty())
    Fail("the frame has no image" + (frame.source.empty() ? "" : " (" + frame.source + ")"));
  if (!frame.depth.empty()) {
    if (frame.depth.type() != CV_32FC1)
      Fail("depth must be CV_32FC1 metres (got type " + std::to_string(frame.depth.type()) + ")");
    if (frame.depth.size() != frame.image.size())
      Fail("depth is " + SizeText(frame.depth) + " but the image is " + SizeText(frame.image));
  }
  if (!frame.valid.empty()) {
    if (frame.valid.type() != CV_8UC1) Fail("the validity mask must be CV_8UC1");
    if (frame.valid.size() != frame.image.size())
      Fail("the validity mask is " + SizeText(frame.valid) + " but the image is " +
           SizeText(frame.image));
  }
  CheckFeatures(depth_features, "depth", frame.image);
  CheckFeatures(intensity_features, "intensity", frame.image);
}

// A foreground mask passed in by the caller (DepthForegroundMask of the frame).
void CheckForeground(const Frame& frame, const cv::Mat& foreground) {
  if (foreground.type() != CV_8UC1) Fail("the foreground mask must be CV_8UC1");
  if (foreground.size() != frame.image.size())
    Fail("the foreground mask is " + SizeText(foreground) + " but the image is " +
         SizeText(frame.image));
}

clusters::DepthRegionOptions RegionOptionsFrom(const DepthClusterOptions& o) {
  clusters::DepthRegionOptions r;
  r.step_m = o.region_step_m;
  r.step_per_m2 = o.region_step_per_m2;
  r.min_area_px = o.region_min_area_px;
  r.crease_threshold = o.region_crease_threshold;
  r.crease_sigma_px = o.region_crease_sigma_px;
  r.crease_concave_only = o.region_crease_concave_only;
  r.neck_px = o.region_neck_px;
  return r;
}

clusters::LinkOptions LinkOptionsFrom(const DepthClusterOptions& o) {
  clusters::LinkOptions l;
  l.window_initial_px = o.window_initial_px;
  l.window_step_px = o.window_step_px;
  l.window_max_px = o.window_max_px;
  l.links_per_keypoint = o.links_per_keypoint;
  l.min_connections = o.min_connections;
  l.min_cluster_members = o.min_cluster_members;
  l.link_by_region = o.connectivity == ClusterConnectivity::kRegions;
  l.segment = o.segment;
  return l;
}

// Step 1 on pixels: the binary foreground image, without the support plane when asked.
cv::Mat Foreground(const Frame& frame, const DepthClusterOptions& options) {
  cv::Mat foreground = clusters::ForegroundMask(frame.depth, frame.ValidMask(), options.min_depth_m,
                                                options.max_depth_m);
  if (options.remove_support_plane) {
    clusters::SupportPlaneOptions plane_options;
    plane_options.distance_m = options.support_plane_distance_m;
    plane_options.distance_relative = options.support_plane_distance_relative;
    plane_options.min_fraction = options.support_plane_min_fraction;
    plane_options.max_behind_fraction = options.support_plane_max_behind_fraction;
    const clusters::SupportPlane plane =
        clusters::FindSupportPlane(frame.depth, foreground, frame.camera, plane_options);
    clusters::RemovePlanePixels(frame.depth, frame.camera, plane, plane_options, foreground);
  }
  return foreground;
}

// Step 1 on the depth keypoints.
std::vector<DepthNode> ForegroundDepthKeypoints(const FeatureSet& depth_features,
                                                const DepthView& view, int* removed) {
  std::vector<DepthNode> nodes;
  std::map<std::pair<float, float>, std::size_t> node_at;  // depth pixel -> node
  for (std::size_t k = 0; k < depth_features.size(); ++k) {
    Eigen::Vector2f pixel;
    const float z = clusters::DepthUnder(view, depth_features.keypoints[k].pixel, &pixel);
    if (!(z > 0.0F)) {  // background or no depth
      ++*removed;
      continue;
    }
    // Keypoints that read their depth at the same pixel are one sample point: one node.
    const auto [at, added] = node_at.emplace(std::make_pair(pixel.x(), pixel.y()), nodes.size());
    if (added)
      nodes.push_back({static_cast<int>(k), pixel, z, {}});
    else
      nodes[at->second].duplicates.push_back(static_cast<int>(k));
  }
  return nodes;
}

// A cluster during the 2D analysis (Sect. 3.2.2).
struct ClusterShape {
  std::vector<int> members;           // indices into the nodes
  std::vector<cv::Point2f> boundary;  // convex hull of the members
  cv::Rect2f box;                     // the boundary's bounding box, for a quick reject
};

ClusterShape ShapeOf(const std::vector<int>& members, const std::vector<DepthNode>& nodes,
                     const FeatureSet& depth_features) {
  ClusterShape shape;
  shape.members = members;
  std::vector<cv::Point2f> points;
  for (int m : members) {
    const Eigen::Vector2f& p = depth_features.keypoints[nodes[m].feature].pixel;
    points.emplace_back(p.x(), p.y());
  }
  // clockwise = false: OpenCV's counter-clockwise (for a y-up frame; on the screen, y down, the
  // order appears clockwise).
  cv::convexHull(points, shape.boundary, /*clockwise=*/false);
  shape.box = cv::boundingRect(shape.boundary);
  return shape;
}

constexpr float kNoMatch = std::numeric_limits<float>::infinity();

// How well an intensity keypoint fits a cluster: the depth difference to the nearest-in-depth of
// its `assignment_neighbours` nearest members that it reaches along a depth-continuous segment,
// or kNoMatch when it is outside the boundary or reaches none.
float FitToCluster(const ClusterShape& shape, const std::vector<DepthNode>& nodes,
                   const DepthView& view, const Eigen::Vector2f& pixel,
                   const Eigen::Vector2f& sample_pixel, float z,
                   const DepthClusterOptions& options) {
  const cv::Point2f p(pixel.x(), pixel.y());
  // The hull's vertices are keypoint positions; a keypoint on the boundary counts as inside.
  const cv::Rect2f grown(shape.box.x - 0.5F, shape.box.y - 0.5F, shape.box.width + 1.0F,
                         shape.box.height + 1.0F);
  if (!grown.contains(p) || cv::pointPolygonTest(shape.boundary, p, false) < 0.0) return kNoMatch;
  if (!options.assignment_requires_continuity) {
    float best = kNoMatch;
    for (int m : shape.members) best = std::min(best, std::abs(nodes[m].z - z));
    return best;
  }
  std::vector<std::pair<float, int>> by_distance;
  for (int m : shape.members) by_distance.emplace_back((nodes[m].pixel - pixel).squaredNorm(), m);
  const std::size_t k = std::min<std::size_t>(by_distance.size(), options.assignment_neighbours);
  std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<std::ptrdiff_t>(k),
                    by_distance.end());
  float best = kNoMatch;
  for (std::size_t i = 0; i < k; ++i) {
    const DepthNode& member = nodes[by_distance[i].second];
    // b is the intensity keypoint: no end-point margin there.
    if (clusters::CheckSegment(view, member.pixel, member.z, sample_pixel, z, options.segment,
                               clusters::MarginAtB::kNo)
            .Linked())
      best = std::min(best, std::abs(member.z - z));
  }
  return best;
}

// The depth under each intensity keypoint (0 = background or none) and the pixel it was read at.
struct KeypointDepths {
  std::vector<float> z;
  std::vector<Eigen::Vector2f> source;
};

// Pixels at least `clearance_px` away from the background and from depth edges (CV_8UC1).
cv::Mat ClearOfBoundaries(const DepthView& view, int clearance_px) {
  cv::Mat clear = view.valid.clone();
  if (!view.edges.empty()) clear.setTo(0, view.edges);
  if (clearance_px > 0) {
    const int side = 2 * clearance_px + 1;
    cv::erode(clear, clear, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)),
              cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  return clear;
}

// The depth under each intensity keypoint. A keypoint without foreground depth, or one that
// straddles a boundary (background or a depth edge within keypoint_clearance_px: its descriptor
// mixes two surfaces, and what shows behind an edge changes with the viewpoint), gets none.
KeypointDepths DepthsOf(const FeatureSet& features, const DepthView& view, int clearance_px) {
  const cv::Mat clear = ClearOfBoundaries(view, clearance_px);
  KeypointDepths depths;
  depths.z.assign(features.size(), 0.0F);
  depths.source.resize(features.size());
  for (std::size_t k = 0; k < features.size(); ++k) {
    const Eigen::Vector2f& p = features.keypoints[k].pixel;
    const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
    if (u < 0 || v < 0 || u >= clear.cols || v >= clear.rows || clear.at<unsigned char>(v, u) == 0)
      continue;
    depths.z[k] = clusters::DepthUnder(view, p, &depths.source[k]);
  }
  return depths;
}

// Sect. 3.2.2: the cluster of every intensity keypoint (-1 = dropped), among the clusters with
// alive[c].
std::vector<int> AssignKeypoints(const std::vector<ClusterShape>& shapes,
                                 const std::vector<bool>& alive,
                                 const std::vector<DepthNode>& nodes, const DepthView& view,
                                 const FeatureSet& intensity, const KeypointDepths& depths,
                                 const DepthClusterOptions& options) {
  std::vector<int> owner(intensity.size(), -1);
  for (std::size_t k = 0; k < intensity.size(); ++k) {
    if (depths.z[k] <= 0.0F) continue;
    float best = kNoMatch;
    for (std::size_t c = 0; c < shapes.size(); ++c) {
      if (!alive[c]) continue;
      const float fit = FitToCluster(shapes[c], nodes, view, intensity.keypoints[k].pixel,
                                     depths.source[k], depths.z[k], options);
      if (fit < best) {
        best = fit;
        owner[k] = static_cast<int>(c);
      }
    }
  }
  return owner;
}

std::vector<int> CountPerCluster(const std::vector<int>& owner, std::size_t clusters) {
  std::vector<int> count(clusters, 0);
  for (int c : owner)
    if (c >= 0) ++count[static_cast<std::size_t>(c)];
  return count;
}

Eigen::Vector3d PointOf(const Keypoint& keypoint, float z, const PinholeCamera& camera) {
  if (keypoint.has_depth) return keypoint.point_camera;
  return camera.Backproject(keypoint.pixel.x(), keypoint.pixel.y(), z);
}

LandmarkCluster MakeLandmark(int id, const ClusterShape& shape, const std::vector<DepthNode>& nodes,
                             std::vector<int> keypoints, const FeatureSet& intensity,
                             const KeypointDepths& depths, const PinholeCamera& camera) {
  LandmarkCluster cluster;
  cluster.id = id;
  cluster.keypoints = std::move(keypoints);
  for (int m : shape.members) {
    cluster.depth_members.push_back(nodes[m].feature);
    for (int d : nodes[m].duplicates) cluster.depth_members.push_back(d);
  }
  std::sort(cluster.depth_members.begin(), cluster.depth_members.end());
  cluster.boundary = shape.boundary;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k : cluster.keypoints) {
    const Eigen::Vector3d p = PointOf(intensity.keypoints[k], depths.z[k], camera);
    sum += p;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  cluster.centroid_camera = sum / static_cast<double>(cluster.keypoints.size());
  cluster.extent = hi - lo;
  return cluster;
}

// kRegions, Sect. 3.2.2: the link components of one region are one surface, one cluster; the
// intensity keypoints (with depth, clear of boundaries) in a cluster's region form its landmark.
// Returns the merged member lists and the owner cluster of every intensity keypoint (-1 = none).
struct RegionAssignment {
  std::vector<std::vector<int>> members;  // per cluster, indices into the nodes
  std::vector<int> owner;                 // per intensity keypoint
};

RegionAssignment AssignByRegion(const std::vector<std::vector<int>>& components,
                                const std::vector<DepthNode>& nodes,
                                const clusters::DepthRegions& regions, const FeatureSet& intensity,
                                const KeypointDepths& depths, bool requires_depth_members) {
  RegionAssignment out;
  std::map<int, int> cluster_of_region;
  if (!requires_depth_members)
    for (int r = 1; r <= regions.count; ++r) {
      cluster_of_region.emplace(r, static_cast<int>(out.members.size()));
      out.members.emplace_back();
    }
  for (const std::vector<int>& component : components) {
    const int region =
        nodes[static_cast<std::size_t>(component.front())].region;  // links stay in a region
    const auto [at, added] =
        cluster_of_region.emplace(region, static_cast<int>(out.members.size()));
    if (added) out.members.emplace_back();
    std::vector<int>& members = out.members[static_cast<std::size_t>(at->second)];
    members.insert(members.end(), component.begin(), component.end());
  }
  for (std::vector<int>& members : out.members) std::sort(members.begin(), members.end());
  out.owner.assign(intensity.size(), -1);
  for (std::size_t k = 0; k < intensity.size(); ++k) {
    if (depths.z[k] <= 0.0F) continue;
    const Eigen::Vector2f& p = depths.source[k];
    const int label = regions.labels.at<int>(static_cast<int>(p.y()), static_cast<int>(p.x()));
    const auto it = cluster_of_region.find(label);
    if (label > 0 && it != cluster_of_region.end()) out.owner[k] = it->second;
  }
  return out;
}

// kRegions: the boundary is the convex hull of the members and the landmark's keypoints (the
// region reaches beyond the silhouette keypoints).
std::vector<cv::Point2f> HullOf(const std::vector<int>& members,
                                const std::vector<DepthNode>& nodes,
                                const FeatureSet& depth_features, const std::vector<int>& keypoints,
                                const FeatureSet& intensity) {
  std::vector<cv::Point2f> points, hull;
  for (int m : members) {
    const Eigen::Vector2f& p =
        depth_features.keypoints[static_cast<std::size_t>(nodes[m].feature)].pixel;
    points.emplace_back(p.x(), p.y());
  }
  for (int k : keypoints) {
    const Eigen::Vector2f& p = intensity.keypoints[static_cast<std::size_t>(k)].pixel;
    points.emplace_back(p.x(), p.y());
  }
  cv::convexHull(points, hull, /*clockwise=*/false);
  return hull;
}

// kRegions, Sect. 3.2.2: one landmark per region that holds a link component, with the region's
// keypoints; regions with fewer than min_cluster_keypoints keypoints are no landmarks (weak
// clusters when they have min_weak_cluster_keypoints).
std::vector<LandmarkCluster> RegionLandmarks(
    const clusters::LinkGraph& graph, const std::vector<DepthNode>& nodes,
    const clusters::DepthRegions& regions, const DepthView& view, const Frame& frame,
    const FeatureSet& depth_features, const FeatureSet& intensity,
    const DepthClusterOptions& options, ClusteringReport& out) {
  std::vector<LandmarkCluster> landmarks;
  if (regions.count == 0 || (graph.clusters.empty() && options.region_requires_depth_members)) {
    out.keypoints_dropped = static_cast<int>(intensity.size());
    return landmarks;
  }
  const KeypointDepths depths = DepthsOf(intensity, view, options.keypoint_clearance_px);
  const RegionAssignment assignment = AssignByRegion(graph.clusters, nodes, regions, intensity,
                                                     depths, options.region_requires_depth_members);
  std::vector<std::vector<int>> keypoints_of(assignment.members.size());
  for (std::size_t k = 0; k < assignment.owner.size(); ++k)
    if (assignment.owner[k] >= 0)
      keypoints_of[static_cast<std::size_t>(assignment.owner[k])].push_back(static_cast<int>(k));
  // Regions below min_cluster_keypoints are weak clusters when they reach
  // min_weak_cluster_keypoints.
  const int min_keypoints =
      options.min_weak_cluster_keypoints > 0
          ? std::min(options.min_weak_cluster_keypoints, options.min_cluster_keypoints)
          : options.min_cluster_keypoints;
  for (std::size_t c = 0; c < assignment.members.size(); ++c) {
    const int keypoints = static_cast<int>(keypoints_of[c].size());
    if (keypoints < min_keypoints) continue;
    ClusterShape shape;
    shape.members = assignment.members[c];
    shape.boundary = HullOf(shape.members, nodes, depth_features, keypoints_of[c], intensity);
    landmarks.push_back(MakeLandmark(static_cast<int>(landmarks.size()), shape, nodes,
                                     std::move(keypoints_of[c]), intensity, depths, frame.camera));
    landmarks.back().weak = keypoints < options.min_cluster_keypoints;
    out.weak_clusters += landmarks.back().weak ? 1 : 0;
    out.linked += static_cast<int>(landmarks.back().depth_members.size());
    out.keypoints_kept += static_cast<int>(landmarks.back().keypoints.size());
  }
  out.clusters = static_cast<int>(landmarks.size());
  out.keypoints_dropped = static_cast<int>(intensity.size()) - out.keypoints_kept;
  return landmarks;
}

}  // namespace

cv::Mat DepthForegroundMask(const Frame& frame, const DepthClusterOptions& options) {
  CheckOptions(options);
  CheckInputs(frame, FeatureSet{}, FeatureSet{});
  if (frame.depth.empty()) return cv::Mat(frame.image.size(), CV_8UC1, cv::Scalar(0));
  return Foreground(frame, options);
}

cv::Mat ForegroundDepthGrey(const Frame& frame, const DepthClusterOptions& options) {
  return ForegroundDepthGrey(frame, DepthForegroundMask(frame, options));
}

cv::Mat ForegroundDepthGrey(const Frame& frame, const cv::Mat& foreground) {
  CheckInputs(frame, FeatureSet{}, FeatureSet{});
  CheckForeground(frame, foreground);
  if (frame.depth.empty()) return cv::Mat(frame.image.size(), CV_8UC1, cv::Scalar(255));
  cv::Mat grey = DepthToGrey(frame.depth, foreground);
  grey.setTo(255, foreground == 0);
  return grey;
}

std::vector<LandmarkCluster> ClusterLandmarks(const Frame& frame, const FeatureSet& depth_features,
                                              const FeatureSet& intensity_features,
                                              const DepthClusterOptions& options,
                                              ClusteringReport* report, const cv::Mat& foreground) {
  CheckOptions(options);
  CheckInputs(frame, depth_features, intensity_features);
  if (!foreground.empty()) CheckForeground(frame, foreground);
  ClusteringReport local;
  ClusteringReport& out = report != nullptr ? *report : local;
  out = ClusteringReport{};
  out.depth_keypoints = static_cast<int>(depth_features.size());
  if (frame.depth.empty()) {  // nothing to cluster on: every keypoint is background
    out.background_removed = out.depth_keypoints;
    out.keypoints_dropped = static_cast<int>(intensity_features.size());
    return {};
  }

  DepthView view;
  view.depth = frame.depth;
  view.valid = foreground.empty() ? Foreground(frame, options) : foreground;
  // Step 1.
  std::vector<DepthNode> nodes = clusters::MergeCloseNodes(
      ForegroundDepthKeypoints(depth_features, view, &out.background_removed),
      options.merge_radius_px, options.segment.depth_threshold_m);
  // Step 2.
  clusters::DepthEdgeOptions edge_options;
  edge_options.alpha = options.deriche_alpha;
  edge_options.omega = options.deriche_omega;
  edge_options.low_step_m = options.edge_low_step_m;
  edge_options.high_step_m = options.edge_high_step_m;
  const bool by_region = options.connectivity == ClusterConnectivity::kRegions;
  // Without depth keypoints nothing is linked; regions may still be clusters of their own.
  const bool need_regions = by_region && (!nodes.empty() || !options.region_requires_depth_members);
  if (!nodes.empty() || need_regions) {
    clusters::DepthEdgeMap edges = clusters::DepthEdges(view.depth, view.valid, edge_options);
    view.edges = edges.edges;
    view.edge_normals = edges.normals;
  }
  clusters::DepthRegions regions;
  if (need_regions) {
    regions = clusters::SegmentDepthRegions(view.depth, view.valid, view.edges,
                                            RegionOptionsFrom(options));
    for (DepthNode& node : nodes)
      node.region =
          clusters::RegionAt(regions, view.depth, node.pixel, node.z, options.region_search_px);
  }
  // Steps 3-4.
  const clusters::LinkGraph graph =
      clusters::LinkDepthKeypoints(nodes, view, LinkOptionsFrom(options));
  if (by_region)
    return RegionLandmarks(graph, nodes, regions, view, frame, depth_features, intensity_features,
                           options, out);

  // Sect. 3.2.2.
  std::vector<ClusterShape> shapes;
  for (const std::vector<int>& members : graph.clusters)
    shapes.push_back(ShapeOf(members, nodes, depth_features));
  const KeypointDepths depths = DepthsOf(intensity_features, view, options.keypoint_clearance_px);
  std::vector<bool> alive(shapes.size(), true);
  std::vector<int> owner =
      AssignKeypoints(shapes, alive, nodes, view, intensity_features, depths, options);
  // Clusters with too few keypoints are no landmarks; their keypoints may still fit a neighbour.
  // Re-assigning among the survivors only adds keypoints to them, so one more pass settles it.
  const std::vector<int> first_count = CountPerCluster(owner, shapes.size());
  bool dropped_any = false;
  for (std::size_t c = 0; c < shapes.size(); ++c)
    if (first_count[c] < options.min_cluster_keypoints) {
      alive[c] = false;
      dropped_any = true;
    }
  if (dropped_any)
    owner = AssignKeypoints(shapes, alive, nodes, view, intensity_features, depths, options);

  std::vector<std::vector<int>> keypoints_of(shapes.size());
  for (std::size_t k = 0; k < owner.size(); ++k)
    if (owner[k] >= 0)
      keypoints_of[static_cast<std::size_t>(owner[k])].push_back(static_cast<int>(k));
  std::vector<LandmarkCluster> landmarks;
  for (std::size_t c = 0; c < shapes.size(); ++c) {
    if (!alive[c]) continue;
    landmarks.push_back(MakeLandmark(static_cast<int>(landmarks.size()), shapes[c], nodes,
                                     std::move(keypoints_of[c]), intensity_features, depths,
                                     frame.camera));
    out.linked += static_cast<int>(landmarks.back().depth_members.size());
    out.keypoints_kept += static_cast<int>(landmarks.back().keypoints.size());
  }
  out.clusters = static_cast<int>(landmarks.size());
  out.keypoints_dropped = static_cast<int>(intensity_features.size()) - out.keypoints_kept;
  return landmarks;
}

}  // namespace cairn
