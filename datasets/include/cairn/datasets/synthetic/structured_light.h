#pragma once
// The three-step phase-shift structured-light rig of seed 000 (cairn/frontend/structured_light.h:
// the rig, the fringe patterns, the decoding) simulated on a synthetic scene: the fringe images a
// camera would take of the scene lit by the projector, decoded to depth as a real sequence would
// be.

#include <cstdint>

#include <opencv2/core.hpp>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/simulated_frame.h"
#include "cairn/frontend/structured_light.h"
#include "cairn/graph/pose.h"

namespace cairn::synthetic {

struct StructuredLightNoise {
  double grey_noise_std = 1.0;    // additive Gaussian noise per image, grey levels
  double ambient = 20.0;          // ambient light, grey levels at albedo 1
  double projector_gain = 200.0;  // projector brightness, grey levels at albedo 1, normal incidence
  // Auto exposure (per frame, like the camera's): ambient and projector_gain are scaled by one
  // factor so that the `exposure_percentile` of the noise-free peak intensity over the lit pixels
  // is `exposure_target` grey levels (factor clamped to [0.1, 10]). Without it a fixed exposure
  // either saturates bright scenes or starves dark faces of modulation (the rubble scenes' albedo
  // spans 0.02-1). false: ambient and projector_gain are used as given.
  bool auto_exposure = true;
  double exposure_percentile = 0.98;  // measured best on the rubble scenes (1-2 % clip)
  double exposure_target = 250.0;
  bool quantize_8bit = true;  // round to 8-bit (CV_8UC1 images); else CV_32FC1
};

// Simulates the rig at T_world_camera: renders the camera view and the projector view (a shadow
// map), for each camera pixel with a surface point P projects P into the projector -> (u_p, v_p);
// lit if inside the projector image, facing it and not shadowed (the projector depth at the
// nearest projector pixel is not in front of P by more than ProjectorShadowTolerance). Intensity
//   I_k = ambient a + gain a cos(incidence) (0.5 + 0.5 cos(2 pi u_p / P + (k - 2) 2 pi / 3)) +
//   noise
// (a: the grey albedo, mean of the linear RGB albedo; ambient and gain after auto exposure),
// clamped to [0, 255], optionally quantised.
// The returned frame has fringe (3 per period), image = the rendered colour (for keypoints),
// depth / valid = DecodeFringes(fringe) with `decode` options and camera; its truth has the pose,
// the noise-free depth, object_ids and face_ids. `both_visible` (optional) gets the CV_8UC1 mask
// (255) of pixels seen by the camera and lit by the projector (the denominator of valid_fraction).
// Deterministic in `seed`. Throws InputError on an invalid calibration or a camera with
// distortion (the renderer is distortion-free).
SimulatedFrame SimulateStructuredLight(const Scene& scene, const ProjectorCalibration& calibration,
                                       const Pose3& T_world_camera,
                                       const StructuredLightNoise& noise, std::uint64_t seed,
                                       cv::Mat* both_visible = nullptr,
                                       const DecodeOptions& decode = {});

// Pixels seen by both camera and projector, from the scene (exact shadow map, as in the simulation;
// ProjectorVisibilityFromDepth in structured_light.h estimates the same from a depth map).
cv::Mat ProjectorVisibility(const Scene& scene, const ProjectorCalibration& calibration,
                            const Pose3& T_world_camera);

}  // namespace cairn::synthetic
