#pragma once
// Time-of-flight accuracy filtering and integration-time control (seed 002, May et al., "3D
// Cameras: 3D Computer Vision of wide Scope", Sect. 3.2).
//
// Accuracy model. The seed's Eq. (7) is Lange's (2000) range-accuracy law for a continuous-wave
// ToF pixel: the range standard deviation is shot-noise limited,
//
//     sigma_R = (L / sqrt(8)) * sqrt(B) / (2 A),      L = c / (2 f_mod) (non-ambiguity range)
//
// with A the demodulated amplitude and B the offset (all light the pixel integrates: background
// I_b plus the active illumination I_l), both in photo-electrons. Camera amplitudes come in sensor
// units, not electrons; with g electrons per unit this becomes
//
//     sigma_R = k * sqrt(I_b + c_l * A) / A,           k = L / (2 sqrt(8 g))   [metres * unit^0.5]
//
// where c_l = I_l / A is the offset the active light adds per unit of amplitude. The seed
// (Sect. 3.2.2, its Eq. (8)) notes that indoors (I_b << I_l) this reduces to sigma_R ~ 1 / sqrt(A);
// since the received amplitude falls as reflectivity / d^2, the accuracy degrades linearly with
// distance. It also notes that I_b >> I_l (a lamp, sunlight) ruins the accuracy: the sqrt(I_b)
// term. Distance enters the estimate through the amplitude, and the threshold below.
//
// Threshold. "Increasing the threshold linearly with the distance for indoor applications
// suggests itself" (Sect. 3.2.2): a pixel is kept iff sigma_R <= a + b * d, d the radial range of
// the pixel (metres, from the depth and the camera ray). The seed filters with a fixed 50 mm
// (Fig. 9), 30 mm (Fig. 14) or 10 / 50 mm (Tables 4-5) on the accuracy; the defaults a = 20 mm,
// b = 10 mm/m give 50 mm at 3 m, the range of its feature-tracking experiment.
//
// Integration-time controller (Sect. 3.2.1, the itemisation): mean intensity I_t of frame t,
// control deviation D_t = I_t - I_a (I_a the set point, 15000 in the seed), and the proportional
// update c_{t+1} = c_t - V_p * D_t of the integration time, here clamped to [min, max].

#include <cstddef>

#include <opencv2/core.hpp>

#include "cairn/frontend/frame.h"

namespace cairn {

struct TofAccuracyModel {
  // k in sigma_R = k * sqrt(I_b + c_l * A) / A, metres * (amplitude unit)^0.5. Default: a 20 MHz
  // SR-2 style sensor (L = 7.49 m) with g = 1 electron per unit: k = L / (2 sqrt(8)) = 1.324 m.
  double k = 7.4948114502 / (2.0 * 2.8284271247461903);
  double background = 0.0;            // I_b, amplitude units (0: indoors, no background light)
  double offset_per_amplitude = 1.0;  // c_l = I_l / A (>= 0)
  // Builds k from a modulation frequency (Hz) and a gain (electrons per amplitude unit).
  static TofAccuracyModel FromSensor(double modulation_frequency_hz, double electrons_per_unit,
                                     double background = 0.0, double offset_per_amplitude = 1.0);
  // The background-dominated limit (I_b >> c_l A) of the same law: sigma_R = sigma_ref * A_ref / A,
  // purely inversely proportional to the amplitude (the form the synthetic `tof` sensor model
  // uses: sigma_reference metres at amplitude_reference). Sets background = 1, c_l = 0.
  static TofAccuracyModel InverseAmplitude(double sigma_reference_m, double amplitude_reference);
};

// Range standard deviation (metres) of one pixel with amplitude A (> 0); +inf for A <= 0 or
// non-finite A. Throws InputError for an invalid model (k <= 0, negative background/offset).
double TofRangeSigma(double amplitude, const TofAccuracyModel& model = {});

struct TofThreshold {
  double a = 0.020;  // metres: accuracy required at d = 0
  double b = 0.010;  // metres per metre of range
  double At(double range_m) const { return a + b * range_m; }
};

// Per-pixel sigma_R (CV_32FC1, metres; +inf where the amplitude is <= 0) of frame.amplitude.
// Throws InputError naming frame.source if the amplitude is missing, not CV_32FC1 (CV_8U/16U/64F
// are converted), or not the depth's size.
cv::Mat TofAccuracyImage(const Frame& frame, const TofAccuracyModel& model = {});

struct TofFilterStats {
  std::size_t candidates = 0;  // pixels valid before filtering (Frame::ValidMask)
  std::size_t kept = 0;        // of those, pixels whose accuracy passes the threshold
};

// Sets frame.valid = (previous ValidMask) AND (sigma_R(A) <= a + b * range), range the radial
// distance of the pixel computed from frame.depth and frame.camera. Requires frame.amplitude
// (InputError naming frame.source otherwise) and a depth image of the same size.
TofFilterStats ApplyTofAccuracyFilter(Frame& frame, const TofAccuracyModel& model = {},
                                      const TofThreshold& threshold = {});

struct IntegrationTimeOptions {
  double set_point = 15000.0;  // I_a, intensity units (the seed's value for its SR-2)
  double gain = 1.0e-4;        // V_p, integration-time units per intensity unit (> 0)
  double initial = 10.0;       // c_0 (e.g. ms)
  double min = 0.1;            // clamp of the integration time, units of c_0, 0 < min < max
  double max = 50.0;
};

// The seed's proportional closed-loop integration-time controller. With a sensor whose mean
// intensity is s * c, the deviation shrinks by (1 - V_p * s) per frame: it converges for
// 0 < V_p * s < 2 (monotonically for V_p * s <= 1).
class IntegrationTimeController {
 public:
  // Throws InputError for gain <= 0, min <= 0 or min >= max, non-finite values, or an initial
  // value outside [min, max].
  explicit IntegrationTimeController(const IntegrationTimeOptions& options = {});
  // Feeds the mean intensity of the frame grabbed with Current(); returns (and keeps) the
  // integration time for the next frame. A non-finite intensity is an InputError.
  double Update(double mean_intensity);
  double Current() const { return current_; }
  // D_t of the last Update (0 before the first).
  double LastDeviation() const { return last_deviation_; }
  const IntegrationTimeOptions& Options() const { return options_; }
  void Reset() {
    current_ = options_.initial;
    last_deviation_ = 0.0;
  }

 private:
  IntegrationTimeOptions options_;
  double current_;
  double last_deviation_ = 0.0;
};

// Mean of a single-channel intensity image (any depth), the controller's input.
double MeanIntensity(const cv::Mat& intensity);

}  // namespace cairn
