#include "cairn/frontend/camera.h"

#include <cmath>

namespace cairn {

bool PinholeCamera::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (width <= 0 || height <= 0)
    return fail("image size must be positive (got " + std::to_string(width) + "x" +
                std::to_string(height) + ")");
  if (!(fx > 0.0) || !std::isfinite(fx)) return fail("fx must be a positive focal length");
  if (!(fy > 0.0) || !std::isfinite(fy)) return fail("fy must be a positive focal length");
  if (!std::isfinite(cx) || !std::isfinite(cy)) return fail("cx, cy must be finite");
  for (double d : distortion)
    if (!std::isfinite(d)) return fail("distortion coefficients must be finite");
  return true;
}

bool PinholeCamera::HasDistortion() const {
  for (double d : distortion)
    if (d != 0.0) return true;
  return false;
}

Eigen::Vector2d PinholeCamera::Project(const Eigen::Vector3d& p) const {
  return Eigen::Vector2d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
}

Eigen::Vector3d PinholeCamera::Backproject(double u, double v, double z) const {
  return Eigen::Vector3d((u - cx) / fx * z, (v - cy) / fy * z, z);
}

std::optional<PinholeCamera> PinholeCamera::TumPreset(const std::string& name) {
  // Calibrations published with the TUM RGB-D benchmark (colour camera, 640x480).
  PinholeCamera c;
  if (name == "fr1") {
    c.fx = 517.3;
    c.fy = 516.5;
    c.cx = 318.6;
    c.cy = 255.3;
    c.distortion = {0.2624, -0.9531, -0.0054, 0.0026, 1.1633};
  } else if (name == "fr2") {
    c.fx = 520.9;
    c.fy = 521.0;
    c.cx = 325.1;
    c.cy = 249.7;
    c.distortion = {0.2312, -0.7849, -0.0033, -0.0001, 0.9172};
  } else if (name == "fr3") {
    c.fx = 535.4;
    c.fy = 539.2;
    c.cx = 320.1;
    c.cy = 247.6;
  } else if (name == "ros-default") {
    c.fx = 525.0;
    c.fy = 525.0;
    c.cx = 319.5;
    c.cy = 239.5;
  } else {
    return std::nullopt;
  }
  return c;
}

}  // namespace cairn
