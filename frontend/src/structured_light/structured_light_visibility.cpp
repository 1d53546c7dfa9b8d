// The camera pixels lit by the projector, estimated from a camera depth map (structured_light.h).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cairn/frontend/structured_light.h"
#include "cairn/graph/error.h"

namespace cairn {

cv::Mat ProjectorVisibilityFromDepth(const cv::Mat& depth_in, const ProjectorCalibration& cal) {
  std::string why;
  if (!cal.IsValid(&why))
    throw InputError("ProjectorVisibilityFromDepth: structured-light calibration: " + why);
  if (depth_in.empty() || depth_in.channels() != 1)
    throw InputError("ProjectorVisibilityFromDepth: depth must be a single-channel image");
  cv::Mat depth;
  depth_in.convertTo(depth, CV_64F);
  const int W = depth.cols, H = depth.rows;
  if (W != cal.camera.width || H != cal.camera.height)
    throw InputError("ProjectorVisibilityFromDepth: depth size " + std::to_string(W) + "x" +
                     std::to_string(H) + " does not match the calibrated camera " +
                     std::to_string(cal.camera.width) + "x" + std::to_string(cal.camera.height));
  const PinholeCamera& pc = cal.projector;
  const Pose3 T_pc = cal.T_camera_projector.inverse();
  const Eigen::Matrix3d R = T_pc.rotation_matrix();
  const Eigen::Vector3d& t = T_pc.translation;

  // Camera points and their projector coordinates.
  std::vector<Eigen::Vector3d> P(static_cast<std::size_t>(W) * H),
      Q(P.size());  // Q = (u_p, v_p, z_p)
  std::vector<char> has(P.size(), 0);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double z = depth.at<double>(v, u);
      if (!(z > 0.0) || !std::isfinite(z)) continue;
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      P[i] = cal.camera.Backproject(u, v, z);
      const Eigen::Vector3d P_projector = R * P[i] + t;
      if (P_projector.z() <= 0.0) continue;
      Q[i] = Eigen::Vector3d(pc.fx * P_projector.x() / P_projector.z() + pc.cx,
                             pc.fy * P_projector.y() / P_projector.z() + pc.cy, P_projector.z());
      has[i] = 1;
    }
  auto continuous = [&](std::size_t a, std::size_t b) {
    if (!has[a] || !has[b]) return false;
    const double za = P[a].z(), zb = P[b].z();
    return std::abs(za - zb) < 0.02 * std::min(za, zb);
  };

  // Rasterise the depth mesh into the projector z-buffer.
  cv::Mat zbuf(pc.height, pc.width, CV_64FC1, cv::Scalar(std::numeric_limits<double>::infinity()));
  auto raster = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(area) < 1e-12) return;
    const int u0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}))));
    const int u1 =
        std::min(pc.width - 1, static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}))));
    const int v0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}))));
    const int v1 =
        std::min(pc.height - 1, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}))));
    for (int y = v0; y <= v1; ++y)
      for (int x = u0; x <= u1; ++x) {
        const double w0 = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / area;
        const double w1 = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
        const double z = w0 * a.z() + w1 * b.z() + w2 * c.z();
        double& cell = zbuf.at<double>(y, x);
        if (z < cell) cell = z;
      }
  };
  for (int v = 0; v + 1 < H; ++v)
    for (int u = 0; u + 1 < W; ++u) {
      const std::size_t i00 = static_cast<std::size_t>(v) * W + u, i10 = i00 + 1, i01 = i00 + W,
                        i11 = i01 + 1;
      if (continuous(i00, i10) && continuous(i00, i01) && continuous(i10, i01))
        raster(Q[i00], Q[i10], Q[i01]);
      if (continuous(i11, i10) && continuous(i11, i01) && continuous(i10, i01))
        raster(Q[i10], Q[i11], Q[i01]);
    }

  const Eigen::Vector3d projector_centre = cal.T_camera_projector.translation;
  cv::Mat visible = cv::Mat::zeros(H, W, CV_8UC1);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      if (!has[i]) continue;
      const Eigen::Vector3d& q = Q[i];
      if (!(q.x() >= -0.5 && q.x() < pc.width - 0.5 && q.y() >= -0.5 && q.y() < pc.height - 0.5))
        continue;
      // Normal from the continuous neighbours (one-sided differences).
      const std::size_t left = u > 0 ? i - 1 : i, right = u + 1 < W ? i + 1 : i;
      const std::size_t up = v > 0 ? i - W : i, down = v + 1 < H ? i + W : i;
      Eigen::Vector3d du = Eigen::Vector3d::Zero(), dv = Eigen::Vector3d::Zero();
      if (right != i && continuous(i, right))
        du = P[right] - P[i];
      else if (left != i && continuous(i, left))
        du = P[i] - P[left];
      if (down != i && continuous(i, down))
        dv = P[down] - P[i];
      else if (up != i && continuous(i, up))
        dv = P[i] - P[up];
      const Eigen::Vector3d n = du.cross(dv);
      if (n.norm() > 0.0) {
        Eigen::Vector3d nn = n.normalized();
        if (nn.dot(-P[i]) < 0.0) nn = -nn;  // face the camera
        if (!(nn.dot(projector_centre - P[i]) > 0.0)) continue;
      }
      const int iu = std::clamp(static_cast<int>(std::lround(q.x())), 0, pc.width - 1);
      const int iv = std::clamp(static_cast<int>(std::lround(q.y())), 0, pc.height - 1);
      const double zb = zbuf.at<double>(iv, iu);
      if (std::isfinite(zb) && zb < q.z() - ProjectorShadowTolerance(q.z())) continue;
      visible.at<unsigned char>(v, u) = 255;
    }
  return visible;
}

}  // namespace cairn
