// Depth-sensor models for synthetic views (synthetic/sensor_models.h).

#include "cairn/datasets/synthetic/sensor_models.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cairn/datasets/synthetic/noise.h"
#include "cairn/graph/error.h"

namespace cairn::synthetic {

const char* ToString(SensorModel model) {
  switch (model) {
    case SensorModel::kNone:
      return "none";
    case SensorModel::kKinect:
      return "kinect";
    case SensorModel::kTof:
      return "tof";
    case SensorModel::kStructuredLight:
      return "structured-light";
  }
  return "none";
}

std::optional<SensorModel> SensorModelFromString(const std::string& text) {
  for (SensorModel m :
       {SensorModel::kNone, SensorModel::kKinect, SensorModel::kTof, SensorModel::kStructuredLight})
    if (text == ToString(m)) return m;
  return std::nullopt;
}

double KinectModel::GaussianCoefficient() const {
  const double q = disparity_step / (focal_length * baseline);
  const double v = sigma_coefficient * sigma_coefficient - q * q / 12.0;
  return v > 0 ? std::sqrt(v) : 0.0;
}

SensorDescription SensorConfig::Describe() const {
  SensorDescription d;
  d.model = ToString(model);
  d.depth_scale = 5000.0;
  d.parameters["color_noise_sigma"] = color_noise_sigma;
  switch (model) {
    case SensorModel::kNone:
      break;
    case SensorModel::kKinect:
      d.parameters["sigma_coefficient"] = kinect.sigma_coefficient;
      d.parameters["focal_length"] = kinect.focal_length;
      d.parameters["baseline"] = kinect.baseline;
      d.parameters["disparity_step"] = kinect.disparity_step;
      d.parameters["edge_threshold"] = kinect.edge_threshold;
      d.parameters["max_incidence_deg"] = kinect.max_incidence_deg;
      d.parameters["min_depth"] = kinect.min_depth;
      d.parameters["max_depth"] = kinect.max_depth;
      break;
    case SensorModel::kTof:
      d.parameters["amplitude_scale"] = tof.amplitude_scale;
      d.parameters["integration_time_ms"] = tof.integration_time_ms;
      d.parameters["sigma_reference"] = tof.sigma_reference;
      d.parameters["amplitude_reference"] = tof.amplitude_reference;
      d.parameters["min_amplitude"] = tof.min_amplitude;
      d.parameters["saturation"] = tof.saturation;
      d.parameters["max_range"] = tof.max_range;
      break;
    case SensorModel::kStructuredLight:
      d.parameters["grey_noise_std"] = structured_light_noise.grey_noise_std;
      d.parameters["ambient"] = structured_light_noise.ambient;
      d.parameters["projector_gain"] = structured_light_noise.projector_gain;
      d.parameters["min_modulation"] = decode.min_modulation;
      d.parameters["saturation_level"] = decode.saturation_level;
      d.parameters["min_depth"] = decode.min_depth;
      d.parameters["max_depth"] = decode.max_depth;
      break;
  }
  return d;
}

cv::Mat KinectDepth(const RenderedView& view, const PinholeCamera& camera, const KinectModel& model,
                    std::uint64_t seed) {
  const cv::Mat& truth = view.depth;
  const int W = truth.cols, H = truth.rows;
  cv::Mat out(H, W, CV_32FC1, cv::Scalar(0));
  NormalSampler gauss(MixSeed(seed, 0x1C1EC7));
  const double fb = model.focal_length * model.baseline;
  const double g = model.GaussianCoefficient();
  const double cos_max = std::cos(model.max_incidence_deg * M_PI / 180.0);
  const bool have_normals = !view.normal_camera.empty();
  for (int y = 0; y < H; ++y) {
    const float* row = truth.ptr<float>(y);
    float* orow = out.ptr<float>(y);
    for (int x = 0; x < W; ++x) {
      const double z = row[x];
      // One normal draw per pixel, surface or not: the noise at a pixel does not depend on the
      // content elsewhere in the image.
      const double n = gauss();
      if (!(z > 0)) continue;
      if (z < model.min_depth || z > model.max_depth) continue;
      float lo = row[x], hi = row[x];
      bool hole = false;
      for (int dy = -1; dy <= 1 && !hole; ++dy) {
        const int yy = y + dy;
        if (yy < 0 || yy >= H) continue;
        const float* r2 = truth.ptr<float>(yy);
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx;
          if (xx < 0 || xx >= W) continue;
          const float v = r2[xx];
          if (!(v > 0)) {
            hole = true;
            break;
          }
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
      if (hole || hi - lo > model.edge_threshold) continue;
      if (have_normals) {
        const cv::Vec3f nc = view.normal_camera.ptr<cv::Vec3f>(y)[x];
        const double rx = (x - camera.cx) / camera.fx, ry = (y - camera.cy) / camera.fy;
        const double cos_inc =
            std::abs(nc[0] * rx + nc[1] * ry + nc[2]) / std::sqrt(rx * rx + ry * ry + 1.0);
        if (cos_inc < cos_max) continue;
      }
      const double zn = z + g * z * z * n;
      if (!(zn > 0)) continue;
      const double d = fb / zn;
      const double dq = model.disparity_step * std::round(d / model.disparity_step);
      if (!(dq > 0)) continue;
      const double zq = fb / dq;
      if (zq < model.min_depth || zq > model.max_depth) continue;
      orow[x] = static_cast<float>(zq);
    }
  }
  return out;
}

TofMeasurement TofDepth(const RenderedView& view, const PinholeCamera& camera,
                        const TofModel& model, std::uint64_t seed) {
  const int W = view.depth.cols, H = view.depth.rows;
  TofMeasurement m;
  m.depth = cv::Mat(H, W, CV_32FC1, cv::Scalar(0));
  m.amplitude = cv::Mat(H, W, CV_32FC1, cv::Scalar(0));
  m.sigma = cv::Mat(H, W, CV_32FC1, cv::Scalar(0));
  NormalSampler gauss(MixSeed(seed, 0x70F));
  const double gain = model.amplitude_scale * model.integration_time_ms;
  for (int y = 0; y < H; ++y) {
    const float* zrow = view.depth.ptr<float>(y);
    const float* rrow = view.range.ptr<float>(y);
    float* drow = m.depth.ptr<float>(y);
    float* arow = m.amplitude.ptr<float>(y);
    float* srow = m.sigma.ptr<float>(y);
    const double ry = (y - camera.cy) / camera.fy;
    for (int x = 0; x < W; ++x) {
      const double n = gauss();  // one draw per pixel (see KinectDepth)
      const double z = zrow[x], r = rrow[x];
      if (!(z > 0) || !(r > 0)) continue;
      double rho = 0.5, cos_inc = 1.0;
      if (!view.albedo.empty()) {
        const cv::Vec3f a = view.albedo.ptr<cv::Vec3f>(y)[x];
        rho = (static_cast<double>(a[0]) + a[1] + a[2]) / 3.0;
      }
      if (!view.normal_camera.empty()) {
        const cv::Vec3f nc = view.normal_camera.ptr<cv::Vec3f>(y)[x];
        const double rx = (x - camera.cx) / camera.fx;
        cos_inc = std::abs(nc[0] * rx + nc[1] * ry + nc[2]) / std::sqrt(rx * rx + ry * ry + 1.0);
      }
      const double amplitude = gain * rho * cos_inc / (r * r);
      arow[x] = static_cast<float>(std::min(amplitude, model.saturation));
      if (amplitude < model.min_amplitude || amplitude >= model.saturation || r > model.max_range)
        continue;
      const double sigma = model.RangeSigma(amplitude);
      const double rm = r + sigma * n;
      if (!(rm > 0)) continue;
      srow[x] = static_cast<float>(sigma);
      drow[x] = static_cast<float>(z * rm / r);
    }
  }
  return m;
}

cv::Mat NoisyColor(const cv::Mat& color, double sigma, std::uint64_t seed) {
  if (sigma <= 0) return color.clone();
  // c is an integer, so round(c + n) = c + round(n): draw round(n) directly from its discrete
  // distribution P(k) = Phi((k + 1/2) / sigma) - Phi((k - 1/2) / sigma), |k| <= 6 sigma, by inverse
  // CDF on 16-bit uniforms (four per 64-bit draw; probabilities below 2^-16 are dropped).
  const int kmax = static_cast<int>(std::ceil(6.0 * sigma));
  std::vector<std::int16_t> table(65536);
  {
    auto cdf = [sigma](double x) { return 0.5 * std::erfc(-x / (sigma * std::sqrt(2.0))); };
    std::size_t pos = 0;
    for (int k = -kmax; k <= kmax && pos < table.size(); ++k) {
      const double upper = k == kmax ? 1.0 : cdf(k + 0.5);
      const auto end = static_cast<std::size_t>(std::min(65536.0, std::round(upper * 65536.0)));
      for (; pos < end; ++pos) table[pos] = static_cast<std::int16_t>(k);
    }
    for (; pos < table.size(); ++pos) table[pos] = static_cast<std::int16_t>(kmax);
  }
  cv::Mat out(color.size(), color.type());
  SplitMix64 rng(MixSeed(seed, 0xC01));
  const int channels = color.channels();
  std::uint64_t bits = 0;
  int left = 0;
  for (int y = 0; y < color.rows; ++y) {
    const std::uint8_t* in = color.ptr<std::uint8_t>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int i = 0; i < color.cols * channels; ++i) {
      if (left == 0) {
        bits = rng();
        left = 4;
      }
      const int k = table[bits & 0xFFFFu];
      bits >>= 16;
      --left;
      o[i] = static_cast<std::uint8_t>(std::clamp(in[i] + k, 0, 255));
    }
  }
  return out;
}

SimulatedFrame SimulateFrame(const Scene& scene, const PinholeCamera& camera,
                             const Pose3& T_world_camera, double timestamp,
                             const SensorConfig& sensor, std::uint64_t seed, cv::Mat* visible) {
  if (sensor.model == SensorModel::kStructuredLight) {
    ProjectorCalibration rig = sensor.rig;
    rig.camera = camera;
    SimulatedFrame out =
        SimulateStructuredLight(scene, rig, T_world_camera, sensor.structured_light_noise,
                                MixSeed(seed, 0x5117), visible, sensor.decode);
    Frame& frame = out.frame;
    frame.timestamp = timestamp;
    if (frame.image.channels() == 3)
      frame.image = NoisyColor(frame.image, sensor.color_noise_sigma, MixSeed(seed, 2));
    return out;
  }
  const RenderedView view = RenderView(scene, camera, T_world_camera);
  SimulatedFrame out;
  out.truth.T_world_camera = T_world_camera;
  out.truth.depth = view.depth;
  out.truth.object_ids = view.object_ids;
  out.truth.face_ids = view.face_ids;
  Frame& frame = out.frame;
  frame.timestamp = timestamp;
  frame.camera = camera;
  frame.image = NoisyColor(view.color, sensor.color_noise_sigma, MixSeed(seed, 2));
  switch (sensor.model) {
    case SensorModel::kNone:
      frame.depth = view.depth.clone();
      break;
    case SensorModel::kKinect:
      frame.depth = KinectDepth(view, camera, sensor.kinect, MixSeed(seed, 1));
      break;
    case SensorModel::kTof: {
      TofMeasurement m = TofDepth(view, camera, sensor.tof, MixSeed(seed, 1));
      frame.depth = m.depth;
      frame.amplitude = m.amplitude;
      break;
    }
    case SensorModel::kStructuredLight:
      break;
  }
  frame.valid = frame.depth > 0.0f;
  return out;
}

}  // namespace cairn::synthetic
