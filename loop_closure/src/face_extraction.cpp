#include "cairn/loop_closure/face_extraction.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "cairn/graph/error.h"
#include "cairn/loop_closure/colour.h"

namespace cairn {

namespace {

constexpr double kPi = 3.14159265358979323846;

void CheckOptions(const FaceExtractionOptions& o) {
  auto fail = [](const std::string& what) { throw InputError("faces: " + what); };
  if (!(o.min_depth_fraction > 0.0 && o.min_depth_fraction <= 1.0))
    fail("min_depth_fraction must be in (0, 1]");
  if (!(o.depth_sigma_min_m > 0.0) || !(o.depth_sigma_per_m2 >= 0.0))
    fail("depth_sigma_min_m must be > 0 and depth_sigma_per_m2 >= 0");
  if (o.max_plane_points < 3) fail("max_plane_points must be >= 3");
  if (!(o.min_inlier_fraction >= 0.0 && o.min_inlier_fraction <= 1.0))
    fail("min_inlier_fraction must be in [0, 1]");
  if (!(o.max_incidence_deg > 0.0 && o.max_incidence_deg < 90.0))
    fail("max_incidence_deg must be in (0, 90)");
  if (!(o.polygon_tolerance > 0.0 && o.polygon_tolerance < 1.0))
    fail("polygon_tolerance must be in (0, 1)");
  if (o.histogram_bins < 4) fail("histogram_bins must be >= 4");
}

// The pixels of each region (index v * width + u), and its bounding box.
struct RegionPixels {
  std::vector<int> pixels;
  int u_min = 0, v_min = 0, u_max = -1, v_max = -1;
};

std::vector<RegionPixels> CollectRegions(const ColourRegions& regions) {
  std::vector<RegionPixels> out(static_cast<std::size_t>(regions.count));
  const cv::Mat& labels = regions.labels;
  for (int v = 0; v < labels.rows; ++v) {
    const int* row = labels.ptr<int>(v);
    for (int u = 0; u < labels.cols; ++u) {
      if (row[u] <= 0) continue;
      RegionPixels& r = out[static_cast<std::size_t>(row[u] - 1)];
      if (r.pixels.empty()) {
        r.u_min = r.u_max = u;
        r.v_min = r.v_max = v;
      }
      r.u_min = std::min(r.u_min, u);
      r.u_max = std::max(r.u_max, u);
      r.v_min = std::min(r.v_min, v);
      r.v_max = std::max(r.v_max, v);
      r.pixels.push_back(v * labels.cols + u);
    }
  }
  return out;
}

// The region's outer boundary in pixels: the longest external contour of its mask.
std::vector<cv::Point> OuterBoundary(const cv::Mat& labels, int label, const RegionPixels& r) {
  const cv::Rect box(r.u_min, r.v_min, r.u_max - r.u_min + 1, r.v_max - r.v_min + 1);
  const cv::Mat mask = labels(box) == label;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, box.tl());
  std::size_t best = 0;
  for (std::size_t i = 1; i < contours.size(); ++i)
    if (contours[i].size() > contours[best].size()) best = i;
  return contours.empty() ? std::vector<cv::Point>{} : contours[best];
}

bool OnImageBorder(const cv::Point& p, const cv::Size& size) {
  return p.x <= 1 || p.y <= 1 || p.x >= size.width - 2 || p.y >= size.height - 2;
}

// In-plane axes: the camera's x axis projected onto the plane (its y axis when x is nearly along
// the normal), and normal x u.
void PlaneAxes(const Eigen::Vector3d& normal, Eigen::Vector3d* u, Eigen::Vector3d* v) {
  Eigen::Vector3d seed = Eigen::Vector3d::UnitX();
  if (std::abs(normal.dot(seed)) > 0.9) seed = Eigen::Vector3d::UnitY();
  *u = (seed - normal * normal.dot(seed)).normalized();
  *v = normal.cross(*u);
}

}  // namespace

FrameFaces ExtractFaces(const Frame& frame, const FeatureSet* keypoints,
                        const FaceExtractionOptions& options) {
  CheckOptions(options);
  if (!frame.depth.empty() && frame.depth.size() != frame.image.size())
    throw InputError("faces: " + frame.source +
                     ": the depth image and the colour image differ in size");
  if (frame.image.empty() || (frame.image.type() != CV_8UC3 && frame.image.type() != CV_8UC1))
    throw InputError("faces: " + frame.source +
                     ": the image must be CV_8UC3 (BGR) or CV_8UC1 (grey), and not empty");
  FrameFaces out;
  out.regions = SegmentColourRegions(frame.image, options.regions);
  out.report.regions = out.regions.count;
  out.report.dropped_small = out.regions.dropped_small;
  const std::vector<RegionPixels> regions = CollectRegions(out.regions);
  if (frame.depth.empty()) {
    out.report.without_depth = out.regions.count;
    return out;
  }
  const cv::Mat valid = frame.ValidMask();
  const PinholeCamera& camera = frame.camera;
  const int width = frame.image.cols;
  const double cos_incidence = std::cos(options.max_incidence_deg * kPi / 180.0);
  std::vector<int> face_of_label(static_cast<std::size_t>(out.regions.count) + 1, -1);

  for (int label = 1; label <= out.regions.count; ++label) {
    const RegionPixels& region = regions[static_cast<std::size_t>(label - 1)];
    // Depth points, evenly sampled.
    std::vector<int> with_depth;
    with_depth.reserve(region.pixels.size());
    for (int index : region.pixels)
      if (valid.data[index]) with_depth.push_back(index);
    if (with_depth.size() < 3 || static_cast<double>(with_depth.size()) <
                                     options.min_depth_fraction * region.pixels.size()) {
      ++out.report.without_depth;
      continue;
    }
    const std::size_t stride = std::max<std::size_t>(
        1, with_depth.size() / static_cast<std::size_t>(options.max_plane_points));
    std::vector<Eigen::Vector3d> points;
    std::vector<double> sigmas;
    for (std::size_t k = 0; k < with_depth.size(); k += stride) {
      const int u = with_depth[k] % width, v = with_depth[k] / width;
      const double z = frame.depth.at<float>(v, u);
      points.push_back(camera.Backproject(u, v, z));
      sigmas.push_back(std::max(options.depth_sigma_min_m, options.depth_sigma_per_m2 * z * z));
    }
    const PlaneFit plane = FitPlaneRobust(points, sigmas, options.plane);
    if (!plane.valid || plane.inlier_fraction < options.min_inlier_fraction) {
      ++out.report.not_planar;
      continue;
    }
    Eigen::Vector3d normal = plane.normal;
    if (normal.dot(plane.centroid) > 0.0) normal = -normal;  // towards the camera
    if (-normal.dot(plane.centroid.normalized()) < cos_incidence) {
      ++out.report.oblique;
      continue;
    }

    // The boundary on the plane: each boundary pixel's ray meets the plane.
    Eigen::Vector3d u_axis, v_axis;
    PlaneAxes(normal, &u_axis, &v_axis);
    const double offset = normal.dot(plane.centroid);
    const std::vector<cv::Point> boundary = OuterBoundary(out.regions.labels, label, region);
    std::vector<cv::Point2f> boundary_plane;
    std::vector<bool> boundary_on_border;
    boundary_plane.reserve(boundary.size());
    for (const cv::Point& p : boundary) {
      const Eigen::Vector3d ray = camera.Backproject(p.x, p.y, 1.0);
      const double along = normal.dot(ray);
      if (!(std::abs(along) > 1e-6)) continue;
      const double t = offset / along;
      if (!(t > 0.0)) continue;
      const Eigen::Vector3d q = t * ray - plane.centroid;
      boundary_plane.emplace_back(static_cast<float>(q.dot(u_axis)),
                                  static_cast<float>(q.dot(v_axis)));
      boundary_on_border.push_back(OnImageBorder(p, frame.image.size()));
    }
    if (boundary_plane.size() < 3) {
      ++out.report.not_planar;
      continue;
    }

    LandmarkFace face;
    face.region_label = label;
    face.normal_camera = normal;
    face.u_axis_camera = u_axis;
    face.v_axis_camera = v_axis;
    face.plane_rms_m = plane.inlier_rms_m;
    face.pixel_count = static_cast<int>(region.pixels.size());
    face.area_m2 = std::abs(cv::contourArea(boundary_plane));
    const cv::Moments moments = cv::moments(boundary_plane);
    Eigen::Vector2d centre(0.0, 0.0);
    if (std::abs(moments.m00) > 0.0)
      centre = {moments.m10 / moments.m00, moments.m01 / moments.m00};
    face.centroid_camera = plane.centroid + centre.x() * u_axis + centre.y() * v_axis;
    const cv::RotatedRect box = cv::minAreaRect(boundary_plane);
    face.extent_m = {std::max(box.size.width, box.size.height),
                     std::min(box.size.width, box.size.height)};

    // Straight segments; a segment counts unless both ends lie on the image border.
    const double perimeter = cv::arcLength(boundary_plane, true);
    std::vector<int> corner_index;
    {
      std::vector<cv::Point2f> simplified;
      cv::approxPolyDP(boundary_plane, simplified, options.polygon_tolerance * perimeter, true);
      // approxPolyDP returns a subset of the input points in cyclic order (from any start):
      // their indices in the boundary, for its border flags.
      for (const cv::Point2f& c : simplified) {
        const auto at = std::find(boundary_plane.begin(), boundary_plane.end(), c);
        corner_index.push_back(static_cast<int>(at - boundary_plane.begin()) %
                               static_cast<int>(boundary_plane.size()));
      }
    }
    std::vector<Eigen::Vector2d> polygon;
    std::vector<bool> include;
    std::size_t on_border = 0;
    for (bool b : boundary_on_border) on_border += b ? 1 : 0;
    face.border_fraction = static_cast<double>(on_border) / boundary_on_border.size();
    for (std::size_t i = 0; i < corner_index.size(); ++i) {
      const int a = corner_index[i], b = corner_index[(i + 1) % corner_index.size()];
      polygon.emplace_back(boundary_plane[static_cast<std::size_t>(a)].x,
                           boundary_plane[static_cast<std::size_t>(a)].y);
      include.push_back(!(boundary_on_border[static_cast<std::size_t>(a)] &&
                          boundary_on_border[static_cast<std::size_t>(b)]));
    }
    face.shape = EdgeOrientationHistogram(polygon, options.histogram_bins, &include);

    // Mean colour over the region's pixels.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int index : region.pixels) {
      const int u = index % width, v = index / width;
      if (frame.image.channels() == 3) {
        const cv::Vec3b bgr = frame.image.at<cv::Vec3b>(v, u);
        sum += Eigen::Vector3d(bgr[2], bgr[1], bgr[0]);
      } else {
        sum += Eigen::Vector3d::Constant(frame.image.at<unsigned char>(v, u));
      }
    }
    face.mean_rgb = sum / (255.0 * static_cast<double>(region.pixels.size()));
    face.mean_lab = SrgbToLab(face.mean_rgb);

    face_of_label[static_cast<std::size_t>(label)] = static_cast<int>(out.faces.size());
    out.faces.push_back(std::move(face));
  }
  out.report.faces = static_cast<int>(out.faces.size());

  // Keypoints with depth inside a face's region and on its plane.
  if (keypoints) {
    std::vector<std::vector<int>> rows(out.faces.size());
    for (std::size_t k = 0; k < keypoints->keypoints.size(); ++k) {
      const Keypoint& kp = keypoints->keypoints[k];
      if (!kp.has_depth) continue;
      const int u = static_cast<int>(std::lround(kp.pixel.x()));
      const int v = static_cast<int>(std::lround(kp.pixel.y()));
      if (u < 0 || v < 0 || u >= out.regions.labels.cols || v >= out.regions.labels.rows) continue;
      const int label = out.regions.labels.at<int>(v, u);
      if (label <= 0) continue;
      const int f = face_of_label[static_cast<std::size_t>(label)];
      if (f < 0) continue;
      LandmarkFace& face = out.faces[static_cast<std::size_t>(f)];
      const double z = kp.point_camera.z();
      const double sigma = std::max(options.depth_sigma_min_m, options.depth_sigma_per_m2 * z * z);
      if (std::abs(face.normal_camera.dot(kp.point_camera - face.centroid_camera)) >
          options.plane.inlier_sigmas * sigma)
        continue;
      face.keypoint_indices.push_back(static_cast<int>(k));
      face.keypoints_camera.push_back(kp.point_camera);
      rows[static_cast<std::size_t>(f)].push_back(static_cast<int>(k));
    }
    for (std::size_t f = 0; f < out.faces.size(); ++f) {
      LandmarkFace& face = out.faces[f];
      if (keypoints->descriptors.empty()) continue;
      face.keypoint_descriptors.create(static_cast<int>(rows[f].size()),
                                       keypoints->descriptors.cols, keypoints->descriptors.type());
      for (std::size_t r = 0; r < rows[f].size(); ++r)
        keypoints->descriptors.row(rows[f][r])
            .copyTo(face.keypoint_descriptors.row(static_cast<int>(r)));
    }
  }
  return out;
}

}  // namespace cairn
