#include "cairn/frontend/tof_accuracy.h"

#include <cmath>
#include <limits>
#include <string>

#include "cairn/graph/error.h"

namespace cairn {
namespace {

constexpr double kSpeedOfLight = 299792458.0;  // m/s

void CheckModel(const TofAccuracyModel& m) {
  if (!(m.k > 0.0) || !std::isfinite(m.k))
    throw InputError("ToF accuracy model: k must be positive and finite");
  if (!(m.background >= 0.0) || !std::isfinite(m.background))
    throw InputError("ToF accuracy model: background must be >= 0 and finite");
  if (!(m.offset_per_amplitude >= 0.0) || !std::isfinite(m.offset_per_amplitude))
    throw InputError("ToF accuracy model: offset_per_amplitude must be >= 0 and finite");
  if (m.background == 0.0 && m.offset_per_amplitude == 0.0)
    throw InputError(
        "ToF accuracy model: background and offset_per_amplitude are both zero "
        "(no shot noise)");
}

std::string Name(const Frame& f) { return f.source.empty() ? std::string("frame") : f.source; }

}  // namespace

TofAccuracyModel TofAccuracyModel::FromSensor(double modulation_frequency_hz,
                                              double electrons_per_unit, double background,
                                              double offset_per_amplitude) {
  if (!(modulation_frequency_hz > 0.0) || !std::isfinite(modulation_frequency_hz))
    throw InputError("ToF accuracy model: modulation frequency must be positive");
  if (!(electrons_per_unit > 0.0) || !std::isfinite(electrons_per_unit))
    throw InputError("ToF accuracy model: electrons per amplitude unit must be positive");
  TofAccuracyModel m;
  const double L = kSpeedOfLight / (2.0 * modulation_frequency_hz);
  m.k = L / (2.0 * std::sqrt(8.0 * electrons_per_unit));
  m.background = background;
  m.offset_per_amplitude = offset_per_amplitude;
  CheckModel(m);
  return m;
}

TofAccuracyModel TofAccuracyModel::InverseAmplitude(double sigma_reference_m,
                                                    double amplitude_reference) {
  if (!(sigma_reference_m > 0.0) || !std::isfinite(sigma_reference_m) ||
      !(amplitude_reference > 0.0) || !std::isfinite(amplitude_reference))
    throw InputError("ToF accuracy model: reference sigma and amplitude must be positive");
  TofAccuracyModel m;
  m.k = sigma_reference_m * amplitude_reference;
  m.background = 1.0;
  m.offset_per_amplitude = 0.0;
  return m;
}

double TofRangeSigma(double amplitude, const TofAccuracyModel& model) {
  CheckModel(model);
  if (!(amplitude > 0.0) || !std::isfinite(amplitude))
    return std::numeric_limits<double>::infinity();
  return model.k * std::sqrt(model.background + model.offset_per_amplitude * amplitude) / amplitude;
}

cv::Mat TofAccuracyImage(const Frame& frame, const TofAccuracyModel& model) {
  CheckModel(model);
  if (frame.amplitude.empty())
    throw InputError(Name(frame) + ": the ToF accuracy filter needs an amplitude image");
  if (frame.amplitude.channels() != 1)
    throw InputError(Name(frame) + ": amplitude image must be single-channel");
  if (!frame.depth.empty() && frame.amplitude.size() != frame.depth.size())
    throw InputError(Name(frame) + ": amplitude size " + std::to_string(frame.amplitude.cols) +
                     "x" + std::to_string(frame.amplitude.rows) + " differs from the depth's " +
                     std::to_string(frame.depth.cols) + "x" + std::to_string(frame.depth.rows));
  cv::Mat amplitude;
  if (frame.amplitude.type() == CV_32FC1) {
    amplitude = frame.amplitude;
  } else {
    frame.amplitude.convertTo(amplitude, CV_32F);
  }
  cv::Mat sigma(amplitude.size(), CV_32FC1);
  for (int v = 0; v < amplitude.rows; ++v) {
    const float* a = amplitude.ptr<float>(v);
    float* s = sigma.ptr<float>(v);
    for (int u = 0; u < amplitude.cols; ++u) s[u] = static_cast<float>(TofRangeSigma(a[u], model));
  }
  return sigma;
}

TofFilterStats ApplyTofAccuracyFilter(Frame& frame, const TofAccuracyModel& model,
                                      const TofThreshold& threshold) {
  if (!std::isfinite(threshold.a) || !std::isfinite(threshold.b) || threshold.a < 0.0 ||
      threshold.b < 0.0)
    throw InputError(Name(frame) + ": ToF threshold a, b must be finite and >= 0");
  if (frame.depth.empty() || frame.depth.type() != CV_32FC1)
    throw InputError(Name(frame) + ": the ToF accuracy filter needs a CV_32FC1 depth image");
  const cv::Mat sigma = TofAccuracyImage(frame, model);  // checks amplitude and sizes
  const cv::Mat before = frame.ValidMask();
  if (before.size() != frame.depth.size() || before.type() != CV_8UC1)
    throw InputError(Name(frame) + ": validity mask must be CV_8UC1 of the depth's size");
  cv::Mat valid(frame.depth.size(), CV_8UC1, cv::Scalar(0));
  TofFilterStats stats;
  const PinholeCamera& cam = frame.camera;
  for (int v = 0; v < frame.depth.rows; ++v) {
    const float* z = frame.depth.ptr<float>(v);
    const float* s = sigma.ptr<float>(v);
    const std::uint8_t* b = before.ptr<std::uint8_t>(v);
    std::uint8_t* out = valid.ptr<std::uint8_t>(v);
    const double y = (v - cam.cy) / cam.fy;
    for (int u = 0; u < frame.depth.cols; ++u) {
      if (!b[u] || !(z[u] > 0.0f) || !std::isfinite(z[u])) continue;
      ++stats.candidates;
      const double x = (u - cam.cx) / cam.fx;
      const double range = z[u] * std::sqrt(1.0 + x * x + y * y);
      if (s[u] <= threshold.At(range)) {
        out[u] = 255;
        ++stats.kept;
      }
    }
  }
  frame.valid = valid;
  return stats;
}

IntegrationTimeController::IntegrationTimeController(const IntegrationTimeOptions& options)
    : options_(options), current_(options.initial) {
  const auto& o = options_;
  if (!std::isfinite(o.set_point) || !std::isfinite(o.gain) || !std::isfinite(o.initial) ||
      !std::isfinite(o.min) || !std::isfinite(o.max))
    throw InputError("integration-time controller: options must be finite");
  if (!(o.gain > 0.0)) throw InputError("integration-time controller: gain must be positive");
  if (!(o.min > 0.0) || !(o.min < o.max))
    throw InputError("integration-time controller: need 0 < min < max");
  if (o.initial < o.min || o.initial > o.max)
    throw InputError("integration-time controller: initial value outside [min, max]");
}

double IntegrationTimeController::Update(double mean_intensity) {
  if (!std::isfinite(mean_intensity))
    throw InputError("integration-time controller: mean intensity is not finite");
  last_deviation_ = mean_intensity - options_.set_point;     // D_t = I_t - I_a
  double next = current_ - options_.gain * last_deviation_;  // c_{t+1} = c_t - V_p D_t
  if (next < options_.min) next = options_.min;
  if (next > options_.max) next = options_.max;
  current_ = next;
  return current_;
}

double MeanIntensity(const cv::Mat& intensity) {
  if (intensity.empty()) throw InputError("mean intensity: empty image");
  if (intensity.channels() != 1) throw InputError("mean intensity: image must be single-channel");
  return cv::mean(intensity)[0];
}

}  // namespace cairn
