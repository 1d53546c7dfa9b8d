#pragma once
// Refines a rigid transform between two RGB-D views from keypoint pairs by their reprojection
// error in both images (each side's 3D point projected into the other view), Gauss-Newton with
// Huber weights. A keypoint's pixel is far more precise than its depth: the bearing error of a
// 1 px detection is ~0.1 degree at f = 525 px, while a Kinect-type depth error of a few
// millimetres at 1-2 m moves a 3D-3D fit by several tenths of a degree. Depth still enters
// through the other view's point, but only by the parallax it causes, so the rotation comes from
// the pixels.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/graph/pose.h"

namespace cairn {

struct ReprojectionRefinementOptions {
  // Standard deviation of a keypoint's pixel at unit scale (keypoint_scale 1), px, > 0.
  double pixel_sigma = 1.0;
  // Huber threshold in standard deviations, > 0: a pair's residual beyond it weighs as |r|.
  double huber_k = 2.0;
  int max_iterations = 10;  // Gauss-Newton steps, >= 1
  // Stop when a step moves the pose less than both, metres and radians, >= 0.
  double translation_tolerance_m = 1e-6;
  double rotation_tolerance_rad = 1e-6;
  int min_pairs = 6;  // fewer pairs with both points in front of both cameras: not converged, >= 3
};

struct ReprojectionRefinementResult {
  bool converged = false;
  Pose3 T_a_b;  // points_a[i] ~ T_a_b * points_b[i]
  // Information of T_a_b in graph/'s tangent [translation, rotation], right perturbation
  // T_a_b * Pose3(Exp(omega), dt): J^T W J with the residuals in standard deviations, plus the
  // prior's.
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  int pairs = 0;        // used at the solution
  int iterations = 0;   // Gauss-Newton steps taken
  double rms_px = 0.0;  // reprojection residual RMS at the solution, px (both images)
  std::string message;  // why it did not converge ("" when it did)
};

/// The keypoint pairs of one registration and what is already known of it.
struct ReprojectionPairs {
  // points_a[i] and points_b[i]: one keypoint seen in view a and in view b, each in its own camera
  // frame (metres, z > 0 along the optical axis, on the undistorted ray of the keypoint's pixel).
  std::vector<Eigen::Vector3d> points_a, points_b;
  // keypoint_scale[i] (> 0; empty = all 1) multiplies pixel_sigma for pair i (a detection scale).
  std::vector<double> keypoint_scale;
  double focal_x = 525.0, focal_y = 525.0;  // px: normalised-plane residuals to pixels, > 0
};

/// Refines T_a_b_guess on the pairs' reprojection errors plus a Gaussian prior centred on the
/// guess with `prior_information` (the tangent of ReprojectionRefinementResult::information; the
/// information of the registration that gave the guess, ICP's for instance; zero: no prior).
/// Never throws on degenerate data (it reports not converged and returns the guess). Throws
/// InputError for size mismatches or invalid options.
ReprojectionRefinementResult RefineByReprojection(
    const ReprojectionPairs& pairs, const Pose3& T_a_b_guess,
    const Eigen::Matrix<double, 6, 6>& prior_information,
    const ReprojectionRefinementOptions& options = {});

}  // namespace cairn
