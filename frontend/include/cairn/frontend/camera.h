#pragma once
// Pinhole camera model with OpenCV's radial-tangential distortion.
//
// Frames: the camera frame has x right, y down, z forward (optical axis), metres. Pixel (u, v) has
// its origin at the centre of the top-left pixel (OpenCV's convention).

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cairn {

struct PinholeCamera {
  int width = 640;  // image size, pixels, > 0
  int height = 480;
  double fx = 525.0;  // focal lengths, pixels
  double fy = 525.0;
  double cx = 319.5;  // principal point, pixels
  double cy = 239.5;
  // OpenCV order k1, k2, p1, p2, k3; all zero = no distortion.
  std::array<double, 5> distortion{};
  // The undistorted normalised rays (x, y at z = 1) of every integer pixel, row-major, when
  // WithPixelRays() built them: Backproject at an integer pixel then reads the table instead of
  // inverting the distortion (the dense loops over a depth image). Shared between copies; not part
  // of the calibration (SameCalibration, IsValid and camera.json ignore it). A table built for
  // a calibration other than the camera's (SameCalibration) is not used.
  struct PixelRays;
  std::shared_ptr<const PixelRays> pixel_rays;

  // False, with the field named, for non-positive sizes or focal lengths, non-finite values.
  bool IsValid(std::string* error) const;
  bool HasDistortion() const;
  // Equal size, intrinsics and distortion.
  bool SameCalibration(const PinholeCamera& other) const;
  // A copy with pixel_rays built (a camera without distortion needs none and is returned as it is).
  PinholeCamera WithPixelRays() const;

  // The pixel where a point in the camera frame (z > 0) appears: the pinhole projection through
  // the distortion (OpenCV's model) when there is one.
  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const;
  // The camera-frame point seen at pixel (u, v) with depth z (along the optical axis): the pixel
  // undistorted (the inverse of Project's distortion, OpenCV's iteration), then scaled to z.
  // Depth images registered to the colour image (TUM, OpenNI) hold z per colour pixel, so the same
  // ray serves both.
  Eigen::Vector3d Backproject(double u, double v, double z) const;

  // The TUM RGB-D calibrations by name: "fr1", "fr2", "fr3", "ros-default" (640x480).
  static std::optional<PinholeCamera> TumPreset(const std::string& name);
};

/// A pixel-ray table (PinholeCamera::pixel_rays): the calibration it holds rays for, and the rays.
struct PinholeCamera::PixelRays {
  PinholeCamera calibration;  // its own pixel_rays empty
  std::vector<float> rays;    // x, y per pixel, row-major
};

}  // namespace cairn
