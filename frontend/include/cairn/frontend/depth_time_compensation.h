#pragma once
// Depth images taken at another instant than the colour image they are registered to (a Kinect or
// an OpenNI/ROS driver stamps the two streams separately): the depth is moved to the colour
// image's instant with the camera's motion between the two instants.

#include <opencv2/core.hpp>

#include "cairn/frontend/camera.h"
#include "cairn/graph/pose.h"

namespace cairn {

/// The camera's motion over `dt_s` seconds at the constant velocity of `T_a_b` (the motion from
/// pose a to pose b) over `interval_s` seconds (> 0): the rotation vector and the translation of
/// T_a_b scaled by dt_s / interval_s (first order: exact for a pure rotation or translation).
Pose3 ScaleMotion(const Pose3& T_a_b, double interval_s, double dt_s);

/// The depth image seen from the colour camera's pose when `T_colour_depth` is the pose of the
/// depth capture in the colour capture's camera frame: every valid pixel (finite positive depth
/// where `valid` is empty or 255) is back-projected, moved by T_colour_depth, projected through
/// `camera` and written to the nearest pixel, the nearest surface winning (z-buffer). Pixels no
/// point lands on are 0 (no data). Returns a new CV_32FC1 image; throws InputError for a depth
/// that is not CV_32FC1, a mask of another size or type than CV_8UC1, or a camera whose size is
/// not the depth's.
cv::Mat MoveDepthToColourTime(const cv::Mat& depth, const cv::Mat& valid,
                              const PinholeCamera& camera, const Pose3& T_colour_depth);

}  // namespace cairn
