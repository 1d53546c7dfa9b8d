#include "cairn/frontend/depth_time_compensation.h"

#include <cmath>
#include <limits>
#include <string>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

// A pixel no point landed on, between two that did at nearly the same depth (a crack of the
// forward warp where the motion stretches the image), gets their mean; a gap wider than one
// pixel or across a depth step stays empty.
void FillCracks(cv::Mat& depth) {
  constexpr float kMaxRelativeStep = 0.02f;
  const cv::Mat source = depth.clone();
  const auto close = [](float a, float b) {
    return a > 0.0f && b > 0.0f && std::abs(a - b) <= kMaxRelativeStep * std::min(a, b);
  };
  for (int v = 1; v + 1 < depth.rows; ++v) {
    const float* above = source.ptr<float>(v - 1);
    const float* row = source.ptr<float>(v);
    const float* below = source.ptr<float>(v + 1);
    float* out = depth.ptr<float>(v);
    for (int u = 1; u + 1 < depth.cols; ++u) {
      if (row[u] > 0.0f) continue;
      if (close(row[u - 1], row[u + 1]))
        out[u] = 0.5f * (row[u - 1] + row[u + 1]);
      else if (close(above[u], below[u]))
        out[u] = 0.5f * (above[u] + below[u]);
    }
  }
}

}  // namespace

Pose3 ScaleMotion(const Pose3& T_a_b, double interval_s, double dt_s) {
  if (!(interval_s > 0.0) || !std::isfinite(dt_s))
    throw InputError("ScaleMotion: interval " + std::to_string(interval_s) + " s and dt " +
                     std::to_string(dt_s) + " s (need interval > 0, finite dt)");
  const Eigen::AngleAxisd rotation(T_a_b.rotation.normalized());
  const double s = dt_s / interval_s;
  return Pose3::FromRotationVector(rotation.axis() * rotation.angle() * s, T_a_b.translation * s);
}

cv::Mat MoveDepthToColourTime(const cv::Mat& depth, const cv::Mat& valid,
                              const PinholeCamera& camera, const Pose3& T_colour_depth) {
  if (depth.type() != CV_32FC1) throw InputError("MoveDepthToColourTime: depth must be CV_32FC1");
  if (!valid.empty() && (valid.type() != CV_8UC1 || valid.size() != depth.size()))
    throw InputError(
        "MoveDepthToColourTime: the validity mask must be CV_8UC1 of the depth's size");
  if (camera.width != depth.cols || camera.height != depth.rows)
    throw InputError("MoveDepthToColourTime: camera " + std::to_string(camera.width) + "x" +
                     std::to_string(camera.height) + " for a depth image of " +
                     std::to_string(depth.cols) + "x" + std::to_string(depth.rows));
  cv::Mat moved(depth.size(), CV_32FC1, cv::Scalar(0.0f));
  const Eigen::Matrix3d R = T_colour_depth.rotation_matrix();
  const Eigen::Vector3d& t = T_colour_depth.translation;
  // The pixels' rays, from the camera's table when it holds this calibration's.
  const bool table = camera.pixel_rays && camera.pixel_rays->calibration.SameCalibration(camera);
  const float* rays = table ? camera.pixel_rays->rays.data() : nullptr;
  for (int v = 0; v < depth.rows; ++v) {
    const float* z_row = depth.ptr<float>(v);
    const unsigned char* valid_row = valid.empty() ? nullptr : valid.ptr<unsigned char>(v);
    for (int u = 0; u < depth.cols; ++u) {
      const float z = z_row[u];
      if (!(z > 0.0f) || !std::isfinite(z) || (valid_row && valid_row[u] != 255)) continue;
      const std::size_t i =
          2 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.cols) +
               static_cast<std::size_t>(u));
      const Eigen::Vector3d p_depth =
          rays ? Eigen::Vector3d(rays[i] * z, rays[i + 1] * z, z) : camera.Backproject(u, v, z);
      const Eigen::Vector3d p = R * p_depth + t;
      if (!(p.z() > 0.0)) continue;
      const Eigen::Vector2d pixel = camera.Project(p);
      const long iu = std::lround(pixel.x());
      const long iv = std::lround(pixel.y());
      if (iu < 0 || iv < 0 || iu >= depth.cols || iv >= depth.rows) continue;
      float& target = moved.at<float>(static_cast<int>(iv), static_cast<int>(iu));
      const auto z_moved = static_cast<float>(p.z());
      if (target == 0.0f || z_moved < target) target = z_moved;
    }
  }
  FillCracks(moved);
  return moved;
}

}  // namespace cairn
