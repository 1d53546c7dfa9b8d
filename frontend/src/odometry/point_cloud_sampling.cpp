#include "point_cloud_sampling.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace cairn::internal {

std::vector<Eigen::Vector3d> SampleCloud(const Frame& frame, const cv::Mat& valid, int stride,
                                         const std::vector<LandmarkCluster>* clusters_only,
                                         float min_depth_m, float max_depth_m) {
  cv::Mat region;
  if (clusters_only != nullptr) {
    region = cv::Mat(frame.depth.size(), CV_8UC1, cv::Scalar(0));
    for (const LandmarkCluster& c : *clusters_only) {
      if (c.weak || c.boundary.size() < 3) continue;  // landmarks only
      std::vector<cv::Point> polygon;
      for (const cv::Point2f& p : c.boundary)
        polygon.emplace_back(static_cast<int>(std::lround(p.x)),
                             static_cast<int>(std::lround(p.y)));
      cv::fillConvexPoly(region, polygon, cv::Scalar(255));
    }
  }
  std::vector<Eigen::Vector3d> cloud;
  cloud.reserve(static_cast<std::size_t>(frame.depth.rows / stride + 1) *
                static_cast<std::size_t>(frame.depth.cols / stride + 1));
  for (int v = stride / 2; v < frame.depth.rows; v += stride) {
    const float* d = frame.depth.ptr<float>(v);
    const unsigned char* ok = valid.ptr<unsigned char>(v);
    const unsigned char* in = region.empty() ? nullptr : region.ptr<unsigned char>(v);
    for (int u = stride / 2; u < frame.depth.cols; u += stride) {
      if (ok[u] == 0 || (in != nullptr && in[u] == 0)) continue;
      const float z = d[u];
      if (!(z >= min_depth_m && z <= max_depth_m) || !std::isfinite(z)) continue;
      cloud.push_back(frame.camera.Backproject(u, v, z));
    }
  }
  return cloud;
}

}  // namespace cairn::internal
