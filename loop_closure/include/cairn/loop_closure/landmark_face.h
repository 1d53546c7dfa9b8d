#pragma once
// A landmark face (seed 003 Sect. 2.2-2.3): a planar region of uniform colour in a keyframe,
// located in 3D with the keyframe's depth, with the signatures place recognition compares.
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cairn/loop_closure/shape_signature.h"

namespace cairn {

struct LandmarkFace {
  int keyframe_id = -1;  // the keyframe it was seen in (-1: not yet assigned)
  int region_label = 0;  // its label in that keyframe's ColourRegions
  // Geometry in the keyframe's camera frame (x right, y down, z forward), metres.
  Eigen::Vector3d centroid_camera = Eigen::Vector3d::Zero();  // area centroid of the boundary
  Eigen::Vector3d normal_camera = -Eigen::Vector3d::UnitZ();  // unit, towards the camera
  // The plane's in-plane axes (unit, u_axis x v_axis = normal): the frame of `shape`'s
  // orientations (u_axis at 0 rad).
  Eigen::Vector3d u_axis_camera = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v_axis_camera = Eigen::Vector3d::UnitY();
  Eigen::Vector2d extent_m = Eigen::Vector2d::Zero();  // sides of the smallest enclosing
                                                       // rectangle in the plane, longer first
  double area_m2 = 0.0;                                // area inside the boundary in the plane
  double plane_rms_m = 0.0;    // RMS distance of the depth inliers to the plane
  double border_fraction = 0;  // share of the boundary on the image border, in [0, 1]
  int pixel_count = 0;         // pixels of the region in the image
  Eigen::Vector3d mean_rgb = Eigen::Vector3d::Zero();  // sRGB, each in [0, 1]
  Eigen::Vector3d mean_lab = Eigen::Vector3d::Zero();  // CIELab (D65) of mean_rgb
  ShapeHistogram shape;  // edge orientations in the plane, image-border edges left out
  // The frontend keypoints with depth inside the region and on the plane: their index in the
  // frame's FeatureSet, their 3D point (camera frame, metres) and descriptor (row k for entry k).
  std::vector<int> keypoint_indices;
  std::vector<Eigen::Vector3d> keypoints_camera;
  cv::Mat keypoint_descriptors;
};

}  // namespace cairn
