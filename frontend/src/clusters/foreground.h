#pragma once
// Internal to the landmark clustering, exposed for its tests: step 1 of seed 000 Sect. 3.2.1, the
// binary background subtraction, on pixels (the foreground mask the later steps work in).
#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cairn/frontend/camera.h"

namespace cairn::clusters {

/// CV_8UC1, 255 where the depth is valid (`valid` non-zero, or finite positive when empty) and in
/// [min_depth_m, max_depth_m]: the seed's binary foreground image (its Fig. 5c).
cv::Mat ForegroundMask(const cv::Mat& depth, const cv::Mat& valid, float min_depth_m,
                       float max_depth_m);

struct SupportPlaneOptions {
  // A pixel is on the plane when its 3D point is within distance_m + distance_relative * z of it.
  float distance_m = 0.015F;
  float distance_relative = 0.005F;
  // The plane is background only if it holds at least this fraction of the foreground pixels.
  float min_fraction = 0.2F;
  // The support plane is the one the scene stands on: at most this fraction of the sampled
  // foreground lies behind it (farther from the camera than the plane by more than
  // behind_factor times the inlier distance). A large face of an object (a slab, a box's side)
  // can hold more pixels than the floor, but the floor around it shows behind it. 1 = no test.
  float max_behind_fraction = 1.0F;
  float behind_factor = 3.0F;
  int iterations = 200;
  int grid_step_px = 8;  // RANSAC runs on every grid_step-th pixel in each direction
  std::uint64_t seed = 1;
};

struct SupportPlane {
  bool found = false;
  Eigen::Vector3d normal_camera = Eigen::Vector3d::UnitZ();  // unit; n . p = offset on the plane
  double offset_m = 0.0;
  double fraction = 0.0;  // of the sampled foreground pixels within the distance
};

/// The dominant plane of the foreground (RANSAC over a pixel grid, refined by least squares on its
/// inliers), or found = false when no plane holds min_fraction of it.
SupportPlane FindSupportPlane(const cv::Mat& depth, const cv::Mat& foreground,
                              const PinholeCamera& camera, const SupportPlaneOptions& options);

/// Clears the plane's pixels from `foreground` (in place); returns how many were cleared.
int RemovePlanePixels(const cv::Mat& depth, const PinholeCamera& camera, const SupportPlane& plane,
                      const SupportPlaneOptions& options, cv::Mat& foreground);

}  // namespace cairn::clusters
