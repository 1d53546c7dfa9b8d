#include "cairn/frontend/camera.h"

#include <cmath>
#include <utility>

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

namespace {

// OpenCV's radial-tangential model on normalised coordinates (k1, k2, p1, p2, k3).
Eigen::Vector2d Distort(const std::array<double, 5>& d, double x, double y) {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return Eigen::Vector2d(x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
                         y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y);
}

// The inverse, by Newton's method on D(x) = xd from x = xd (the model's 2x2 Jacobian): within the
// image of the TUM calibrations 3-5 steps reach 1e-12 in normalised coordinates.
Eigen::Vector2d Undistort(const std::array<double, 5>& d, double xd, double yd) {
  const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3], k3 = d[4];
  double x = xd, y = yd;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dradial = k1 + r2 * (2.0 * k2 + 3.0 * r2 * k3);  // d radial / d r2
    const double fx = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x) - xd;
    const double fy = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y - yd;
    const double a = radial + 2.0 * x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x;  // dfx/dx
    const double b = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;  // dfx/dy = dfy/dx
    const double c = radial + 2.0 * y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x;  // dfy/dy
    const double det = a * c - b * b;
    if (!(std::abs(det) > 1e-12)) break;  // outside the model's invertible range
    const double step_x = (c * fx - b * fy) / det, step_y = (a * fy - b * fx) / det;
    x -= step_x;
    y -= step_y;
    if (std::abs(step_x) + std::abs(step_y) < 1e-13) break;
  }
  return Eigen::Vector2d(x, y);
}

}  // namespace

Eigen::Vector2d PinholeCamera::Project(const Eigen::Vector3d& p) const {
  double x = p.x() / p.z(), y = p.y() / p.z();
  if (HasDistortion()) {
    const Eigen::Vector2d xy = Distort(distortion, x, y);
    x = xy.x();
    y = xy.y();
  }
  return Eigen::Vector2d(fx * x + cx, fy * y + cy);
}

Eigen::Vector3d PinholeCamera::Backproject(double u, double v, double z) const {
  double x = (u - cx) / fx, y = (v - cy) / fy;
  // The range check comes first: it rejects NaN and out-of-range coordinates, for which the
  // integer casts below are undefined.
  if (pixel_rays && u >= 0.0 && v >= 0.0 && u < width && v < height) {
    const int iu = static_cast<int>(u), iv = static_cast<int>(v);
    const PixelRays& t = *pixel_rays;
    if (iu == u && iv == v && t.calibration.SameCalibration(*this)) {
      const std::size_t i = 2 * (static_cast<std::size_t>(iv) * static_cast<std::size_t>(width) +
                                 static_cast<std::size_t>(iu));
      return Eigen::Vector3d(t.rays[i] * z, t.rays[i + 1] * z, z);
    }
  }
  if (HasDistortion()) {
    const Eigen::Vector2d xy = Undistort(distortion, x, y);
    x = xy.x();
    y = xy.y();
  }
  return Eigen::Vector3d(x * z, y * z, z);
}

bool PinholeCamera::SameCalibration(const PinholeCamera& o) const {
  return width == o.width && height == o.height && fx == o.fx && fy == o.fy && cx == o.cx &&
         cy == o.cy && distortion == o.distortion;
}

PinholeCamera PinholeCamera::WithPixelRays() const {
  if (!HasDistortion() || (pixel_rays && pixel_rays->calibration.SameCalibration(*this)))
    return *this;
  auto table = std::make_shared<PixelRays>();
  table->calibration = *this;
  table->calibration.pixel_rays.reset();
  table->rays.reserve(2 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d p = table->calibration.Backproject(u, v, 1.0);
      table->rays.push_back(static_cast<float>(p.x()));
      table->rays.push_back(static_cast<float>(p.y()));
    }
  PinholeCamera c = *this;
  c.pixel_rays = std::move(table);
  return c;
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
