#pragma once
// Three-step phase-shift structured light (seed 000 Sect. 3.1, Eqs. 1-3):
//   I_k = I' + I'' cos(phi + (k - 2) alpha),  k = 1, 2, 3,  alpha = 2 pi / 3
//   I' = (I1 + I2 + I3) / 3,  phi = atan2(sqrt(3) (I1 - I3), 2 I2 - I1 - I3),
//   I'' = sqrt(3 (I1 - I3)^2 + (2 I2 - I1 - I3)^2) / 3.
// The projector shows vertical fringes: phase is a function of the projector column u_p. Depth
// comes from intersecting each camera ray with the projector plane of its unwrapped column.
//
// Conventions
//  - Projector pixel coordinates follow OpenCV (origin at the centre of the top-left pixel), as for
//    cameras. The pattern of period P (projector pixels) has absolute phase phi = 2 pi u_p / P at
//    projector column u_p, so u_p = phi P / (2 pi) (u_p = 0 is the centre of column 0). The k-th
//    image of a group (k = 1, 2, 3) shows 0.5 + 0.5 cos(2 pi u_p / P + (k - 2) 2 pi / 3).
//  - Images come in groups of three (I1, I2, I3), one group per period, in calibration.periods
//    order (coarse to fine).
//
// Phase unwrapping: temporal multi-frequency (hierarchical). The coarsest period covers the whole
// projector width, so its wrapped phase is already absolute; every finer phase is unwrapped
// pixel by pixel with the next coarser estimate,
//   k = round((phi_coarse P_coarse / P_fine - phi_fine) / 2 pi),  phi_fine_abs = phi_fine + 2 pi k,
// and the residual (phi_coarse P_coarse / P_fine - phi_fine_abs) is the consistency check: if it
// exceeds DecodeOptions::max_unwrap_residual the pixel is invalid (a specular/mixed pixel, or noise
// that risks a wrong fringe order). Why temporal, not spatial: rubble is full of depth
// discontinuities and projector shadows that cut the phase map into islands; spatial (quality-
// guided) unwrapping cannot know the fringe order across a jump or of an isolated island and
// mis-orders fringes there (an error of a whole period, i.e. centimetres), whereas the temporal
// method decides every pixel independently and never propagates an error. Cost: 3 images per
// extra period. The default uses 5 periods (15 images; 24 fps with a 360 Hz DLP) with ratios of
// 3.5: the rubble scenes have dark faces (5 % of the pixels below 2.5 % albedo) whose modulation is
// only 2-4 grey levels, phase noise ~0.3 rad; the ratio r must keep r * sigma_phi well below pi,
// and a 3-level {1200, 120, 12} hierarchy (ratio 10) mis-orders those pixels (measured: RMS 2.8 mm
// with metre outliers, 88 % valid, against 0.7 mm and 96 % for the default). With a single period
// shorter than the projector width, DecodeFringes falls back to quality- guided spatial unwrapping
// (flood fill in order of decreasing modulation); the fringe order of each connected region is
// chosen so that most of its pixels fall inside [min_depth, max_depth] (ties: nearest the middle).
// That fallback is only correct on continuous surfaces whose regions span less than one fringe of
// depth ambiguity; prefer several periods.
//
// Fringe sequence on disk (written by `cairn synth --sensor structured-light`, read by
// `cairn decode` and FringeSequenceSource):
//   DIR/camera.json          a JSON object with a top-level "projector" block (the object written
//                            by ProjectorCalibrationToJson); other keys are ignored here.
//   DIR/fringe/<stamp>_<k>.png  8-bit grey (or 16-bit, scaled to 0-255 by /257) fringe images,
//                            <stamp> the timestamp printed "%.6f", k = 0 .. 3 G - 1 (0-based,
//                            group-major: images 3g, 3g+1, 3g+2 are I1, I2, I3 of periods[g]).
//   DIR/fringe.txt           optional list, one line per frame: "timestamp path_0 ... path_{3G-1}"
//                            (paths relative to DIR, '#' comments). Without it, fringe/ is scanned
//                            for the <stamp>_<k>.png names above.
//   DIR/groundtruth.txt      optional TUM trajectory T_world_camera.
//   DIR/depth_gt/<stamp>.tiff optional noise-free depth, CV_32FC1 metres (the error statistics).
//
// The "projector" JSON block:
//   {"camera":    {"width":640, "height":480, "fx":..., "fy":..., "cx":..., "cy":...,
//                  "distortion":[k1, k2, p1, p2, k3]},
//    "projector": {same fields; distortion must be zero},
//    "T_camera_projector": {"translation":[x, y, z], "quaternion_xyzw":[qx, qy, qz, qw]},
//    "periods":   [1200, 343, 98, 28, 8]}

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cairn/frontend/camera.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/frame_truth.h"
#include "cairn/graph/pose.h"

namespace cairn {

struct ProjectorCalibration {
  PinholeCamera camera;      // the camera taking the fringe images
  PinholeCamera projector;   // the projector as an inverse camera (its pixel grid)
  Pose3 T_camera_projector;  // projector frame in the camera frame
  // Fringe periods in projector pixels, one three-image group per period, coarse to fine; the
  // coarsest must cover the projector width (period >= width) so its phase is unambiguous.
  // Several periods -> temporal unwrapping; one period < width -> spatial fallback (see above).
  std::vector<double> periods{1200.0, 343.0, 98.0, 28.0, 8.0};
  // False, with the field named, for: invalid camera/projector, projector distortion (the column
  // "plane" is only a plane without it), no periods, a non-positive or non-finite period,
  // periods not strictly decreasing, a coarsest period below the projector width (with more than
  // one period), a non-finite pose or a projector centre at the camera centre (no baseline).
  bool IsValid(std::string* error) const;
};

// The default rig (documented in structured_light_calibration.cpp): a 640x480 camera (f = 600 px,
// 56 x 44 deg) and a 1024x768 projector (f = 900 px, 59 x 46 deg) 0.20 m to the camera's right
// (+x), toed in about y so that the optical axes cross at z = 1.05 m, the middle of seed 000's
// 0.7-1.4 m working range. Periods {1200, 343, 98, 28, 8}: depth sensitivity at 1 m is about
// z^2 / (b f_p) = 5.6 mm per projector pixel, so the 8 px fine period gives 0.7 mm per 0.1 rad
// of phase noise (the phase noise is about 0.82 sigma / I'', i.e. 0.02 rad at I'' = 40).
ProjectorCalibration DefaultStructuredLightRig();

struct DecodeOptions {
  // I'' below this (grey levels) -> invalid (low modulation). 2 grey levels: with 1 grey level of
  // noise the phase is still good to ~0.4 rad there, which the 3.5 period ratios of the default rig
  // can unwrap; raise it for rigs with large period ratios (8 for ratio 10).
  double min_modulation = 2.0;
  double saturation_level = 254.0;  // any I_k at or above this -> invalid (saturated/specular)
  double min_depth = 0.3, max_depth = 5.0;  // metres
  // Temporal unwrapping: maximum |residual| (radians of the finer phase) between the scaled
  // coarser phase and the unwrapped finer phase; larger -> invalid. A wrong fringe order needs an
  // error of pi; an undetected one needs 2 pi - 2.2 = 4.1 rad, rejected here first.
  double max_unwrap_residual = 2.2;
  // Isolated fringe-order errors: a valid pixel needs at least this many valid 8-neighbours whose
  // projector column is within half the finest period of its own (noise makes fringe-order errors
  // independent per pixel, so a wrong pixel has no support; real surfaces do). 0 disables.
  int min_neighbour_support = 2;
};

struct DecodedFringes {
  cv::Mat texture;          // CV_32FC1, I' of the finest group
  cv::Mat modulation;       // CV_32FC1, I'' (of the finest group)
  cv::Mat wrapped_phase;    // CV_32FC1, finest group, (-pi, pi]
  cv::Mat unwrapped_phase;  // CV_32FC1, absolute phase of the finest group (2 pi u_p / period)
  cv::Mat depth;            // CV_32FC1 metres, 0 = invalid
  cv::Mat valid;            // CV_8UC1 255 = valid
};

// Eqs. 1-3 on one group: I' (texture), I'' (modulation), wrapped phase in (-pi, pi]; CV_32FC1
// outputs. Inputs CV_8UC1, CV_16UC1 (grey levels as stored) or CV_32FC1, same size.
struct ThreeStepPhase {
  cv::Mat texture, modulation, wrapped_phase;
};
ThreeStepPhase ComputeThreeStepPhase(const cv::Mat& i1, const cv::Mat& i2, const cv::Mat& i3);

// Decodes fringe images (3 per period, in calibration.periods order). Throws InputError on a wrong
// number of images, size mismatch or an invalid calibration.
DecodedFringes DecodeFringes(const std::vector<cv::Mat>& images,
                             const ProjectorCalibration& calibration,
                             const DecodeOptions& options = {});

// The same with the per-pixel camera rays and triangulation constants computed once (use it for
// sequences: DecodeFringes builds one per call).
class FringeDecoder {
 public:
  // Throws InputError if the calibration or options are invalid.
  explicit FringeDecoder(const ProjectorCalibration& calibration,
                         const DecodeOptions& options = {});
  DecodedFringes Decode(const std::vector<cv::Mat>& images) const;
  const ProjectorCalibration& calibration() const { return calibration_; }
  const DecodeOptions& options() const { return options_; }

  // Depth (camera z) of the camera pixel (u, v) on the projector plane of column u_p; 0 if the
  // ray is parallel to the plane or the intersection is behind the camera.
  double TriangulateColumn(double u, double v, double u_p) const;

 private:
  ProjectorCalibration calibration_;
  DecodeOptions options_;
  cv::Mat ray_x_, ray_y_;  // CV_64FC1 normalised undistorted ray (x, y, 1) per pixel
  double a_ = 0, b_ = 0;   // c0 . t and c2 . t (c_i: columns of R_camera_projector)
  Eigen::Matrix3d R_;
};

// The projector's fringe pattern, CV_32FC1 in [0, 1] at the projector's resolution: group period
// `period`, image k in 1..3: 0.5 + 0.5 cos(2 pi u_p / period + (k - 2) 2 pi / 3).
cv::Mat ProjectorFringePattern(const PinholeCamera& projector, double period, int k);

// ---- Projector visibility ------------------------------------------------------------------

// Shadow-map tolerance (metres) at depth z (metres): a surface point is shadowed when the
// projector sees another surface in front of it by more than 2 mm + 1 % of z.
inline double ProjectorShadowTolerance(double z) { return 0.002 + 0.01 * z; }

// The camera pixels lit by the projector, from a camera depth map alone (CV_32FC1 metres, 0 =
// nothing), e.g. depth_gt on disk: the depth map is meshed (neighbouring pixels closer than 2 % in
// depth) and rasterised into a projector z-buffer; a pixel is visible (255 in the CV_8UC1 result)
// if it projects inside the projector, faces it (by the mesh normal) and is not behind the
// z-buffer by more than ProjectorShadowTolerance. The fringe simulation (cairn::datasets) computes
// the same mask exactly from the scene.
cv::Mat ProjectorVisibilityFromDepth(const cv::Mat& depth, const ProjectorCalibration& calibration);

// ---- Calibration JSON -----------------------------------------------------------------------

// The "projector" block (see the top of this file) as JSON text (an object, pretty-printed).
std::string ProjectorCalibrationToJson(const ProjectorCalibration& calibration);
// Parses either a whole camera.json (with a top-level "projector" key) or the block itself;
// `name` (the file) is used in errors, which name the field ("camera.json: projector.periods[1]:
// ..."). The result is IsValid-checked (InputError otherwise).
ProjectorCalibration ProjectorCalibrationFromJson(const std::string& json_text,
                                                  const std::string& name);
// Reads a file and parses it with ProjectorCalibrationFromJson.
ProjectorCalibration ReadProjectorCalibration(const std::string& camera_json_path);

// ---- Fringe sequences on disk ---------------------------------------------------------------

struct FringeFrameEntry {
  double timestamp = 0.0;
  std::string stamp;               // the timestamp as written in the file names ("%.6f")
  std::vector<std::string> paths;  // absolute or DIR-relative paths, 3 per period
};

// The frames of a fringe folder (fringe.txt, else the fringe/<stamp>_<k>.png names), sorted by
// time. Throws InputError naming the file for a missing folder, an empty or unsorted list, or a
// frame without exactly `images_per_frame` images.
std::vector<FringeFrameEntry> ListFringeFrames(const std::string& dir,
                                               std::size_t images_per_frame);

// Reads one fringe image: CV_8UC1 as is, 16-bit scaled by 1/257 to CV_32FC1, colour converted to
// grey. Throws InputError naming the path if it is missing or unreadable.
cv::Mat ReadFringeImage(const std::string& path);

// A FrameSource over a fringe folder: decodes every frame; image = texture as 8-bit grey, depth /
// valid = decoded, fringe = the images. Its truth (LastTruth): T_world_camera from groundtruth.txt
// (matched by timestamp within 1 ms) and depth from depth_gt/<stamp>.tiff when present.
class FringeSequenceSource : public FrameSource {
 public:
  explicit FringeSequenceSource(const std::string& dir, const DecodeOptions& options = {});
  std::optional<Frame> Next() override;
  const FrameTruth* LastTruth() const override { return last_truth_ ? &*last_truth_ : nullptr; }
  std::size_t Size() const override { return entries_.size(); }
  const PinholeCamera& Camera() const override { return decoder_->calibration().camera; }
  const ProjectorCalibration& Calibration() const { return decoder_->calibration(); }
  const std::vector<FringeFrameEntry>& Entries() const { return entries_; }

 private:
  std::string dir_;
  std::optional<FringeDecoder> decoder_;
  std::vector<FringeFrameEntry> entries_;
  std::vector<std::pair<double, Pose3>> truth_;
  std::optional<FrameTruth> last_truth_;  // of the frame Next() returned last, if it has any
  std::size_t next_ = 0;
};

}  // namespace cairn
