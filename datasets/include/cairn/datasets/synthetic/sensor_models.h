#pragma once
// Depth-sensor models applied to a rendered view (renderer.h). Every model is deterministic in
// its seed (noise.h: splitmix64, normal deviates by the ziggurat method; the same numbers on every
// platform).
//
// none: the exact rendered depth, z_meas = z.
//
// kinect (structured-light disparity camera, Khoshelham & Elberink 2012):
//   total error std   sigma_z(z) = c z^2,  c = 1.425e-3 m^-1
//   disparity         d = f b / (z + n),   n ~ N(0, sigma_g(z)^2)
//   quantisation      d_q = s round(d / s),  s = 1/8 pixel,  z_meas = f b / d_q
//   with f = 580 px, b = 0.075 m. Quantising d in steps s quantises z in steps
//   dz(z) = z^2 s / (f b) (2.874e-3 z^2), adding dz^2 / 12 of variance, so the Gaussian part is
//   sigma_g(z) = z^2 sqrt(c^2 - (s / (f b))^2 / 12) = 1.159e-3 z^2 and the total std is c z^2.
//   Missing depth (0): at depth edges (max - min of the true depth in the 3x3 neighbourhood
//   > edge_threshold, or a neighbour without a surface), at grazing angles (incidence between the
//   viewing ray and the surface normal > max_incidence_deg) and outside [min_depth, max_depth].
//
// tof (continuous-wave time of flight, seed 002):
//   amplitude         A = k T rho cos(theta) / r^2
//   (k: amplitude_scale, per ms of integration time at 1 m; T: integration_time_ms; rho: the grey
//   albedo = mean of the linear RGB albedo; theta: incidence angle; r: range in metres)
//   range noise       r_meas = r + n,  n ~ N(0, sigma_r^2),  sigma_r = sigma_ref A_ref / A
//   (inversely proportional to the amplitude), z_meas = z r_meas / r. Pixels with A < min_amplitude
//   or A >= saturation, or beyond the unambiguous range, have no depth. The amplitude image is
//   noise-free A (clamped at saturation), returned in Frame::amplitude.
//
// structured-light: the three-step phase-shift rig of seed 000 (synthetic/structured_light.h,
//   SimulateStructuredLight): fringe images rendered from the projector model, decoded to depth.
//
// Colour noise (every model): c_meas = clamp(round(c + N(0, sigma^2)), 0, 255) per channel
// (sampled as c + round(n) from the discrete distribution of round(n)).

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "cairn/datasets/synthetic/renderer.h"
#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/simulated_frame.h"
#include "cairn/datasets/synthetic/structured_light.h"
#include "cairn/frontend/camera_io.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/structured_light.h"

namespace cairn::synthetic {

enum class SensorModel { kNone, kKinect, kTof, kStructuredLight };

const char* ToString(SensorModel model);  // "none", "kinect", "tof", "structured-light"
std::optional<SensorModel> SensorModelFromString(const std::string& text);  // nullopt: unknown

struct KinectModel {
  double sigma_coefficient = 1.425e-3;  // c: total depth error std = c z^2 (m)
  double focal_length = 580.0;          // f, pixels (the IR camera)
  double baseline = 0.075;              // b, metres
  double disparity_step = 0.125;        // s, pixels
  double edge_threshold = 0.03;         // metres, 3x3 depth range
  double max_incidence_deg = 75.0;
  double min_depth = 0.5, max_depth = 5.0;
  // Std of the Gaussian part sigma_g(z) / z^2 (see the top of the file); 0 if quantisation alone
  // exceeds c.
  double GaussianCoefficient() const;
};

struct TofModel {
  double amplitude_scale = 5000.0;      // k: A at 1 m, rho = 1, normal incidence, per ms
  double integration_time_ms = 1.0;     // T
  double sigma_reference = 0.005;       // sigma_ref: range noise std (m) at A = A_ref
  double amplitude_reference = 1000.0;  // A_ref
  double min_amplitude = 20.0;
  double saturation = 30000.0;
  double max_range = 7.5;  // unambiguous range, metres (20 MHz modulation)
  double RangeSigma(double amplitude) const {
    return sigma_reference * amplitude_reference / amplitude;
  }
};

struct SensorConfig {
  SensorModel model = SensorModel::kNone;
  KinectModel kinect;
  TofModel tof;
  double color_noise_sigma = 1.0;  // grey levels (8-bit) per channel; 0 = none
  // structured-light
  ProjectorCalibration rig = DefaultStructuredLightRig();
  StructuredLightNoise structured_light_noise;
  DecodeOptions decode;
  // The description written to camera.json ("sensor": {"model": ..., parameters}).
  SensorDescription Describe() const;
};

// Kinect depth (CV_32FC1, 0 = missing) from a rendered view.
cv::Mat KinectDepth(const RenderedView& view, const PinholeCamera& camera, const KinectModel& model,
                    std::uint64_t seed);

struct TofMeasurement {
  cv::Mat depth;      // CV_32FC1, 0 = missing
  cv::Mat amplitude;  // CV_32FC1, sensor units
  cv::Mat sigma;      // CV_32FC1, the range noise std used per pixel (m), 0 where no depth
};
TofMeasurement TofDepth(const RenderedView& view, const PinholeCamera& camera,
                        const TofModel& model, std::uint64_t seed);

// The colour image with Gaussian noise (CV_8UC3 in, CV_8UC3 out).
cv::Mat NoisyColor(const cv::Mat& color, double sigma, std::uint64_t seed);

// Renders the scene at T_world_camera and applies the sensor: the frame has image (noisy colour),
// depth (+ valid), camera, amplitude (tof) and fringe (structured light); its truth has the pose,
// the noise-free depth, object_ids and face_ids. `visible` (optional, structured light) receives
// the mask of pixels seen by both camera and projector. For structured light the camera must be
// the rig's camera (SensorConfig::rig.camera). Throws InputError for an invalid camera.
SimulatedFrame SimulateFrame(const Scene& scene, const PinholeCamera& camera,
                             const Pose3& T_world_camera, double timestamp,
                             const SensorConfig& sensor, std::uint64_t seed,
                             cv::Mat* visible = nullptr);

}  // namespace cairn::synthetic
