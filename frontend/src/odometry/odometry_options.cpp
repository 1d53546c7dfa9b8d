#include "cairn/frontend/visual_odometry.h"

#include <string>

#include "cairn/graph/error.h"

namespace cairn {

const char* ToString(OdometryMode mode) {
  switch (mode) {
    case OdometryMode::kSift:
      return "sift";
    case OdometryMode::kOrb:
      return "orb";
    case OdometryMode::kDsig:
      return "dsig";
  }
  return "unknown";
}

std::optional<OdometryMode> OdometryModeFromString(const std::string& text) {
  for (OdometryMode m : {OdometryMode::kSift, OdometryMode::kOrb, OdometryMode::kDsig})
    if (text == ToString(m)) return m;
  return std::nullopt;
}

const char* ToString(Registration registration) {
  switch (registration) {
    case Registration::kFirst:
      return "first";
    case Registration::kKeyframe:
      return "keyframe";
    case Registration::kPreviousFrame:
      return "previous_frame";
    case Registration::kConstantVelocity:
      return "constant_velocity";
  }
  return "unknown";
}

OdometryOptions OdometryOptions::ForMode(OdometryMode mode) {
  OdometryOptions options;
  options.mode = mode;
  if (mode == OdometryMode::kOrb) {
    options.features.detection_scale = 0.5;
    options.icp.translation_tolerance_m = 3e-4;
    options.icp.rotation_tolerance_rad = 3e-4;
  }
  return options;
}

OdometryStageTimes& OdometryStageTimes::operator+=(const OdometryStageTimes& o) {
  detect_intensity += o.detect_intensity;
  detect_depth += o.detect_depth;
  cluster += o.cluster;
  match += o.match;
  ransac += o.ransac;
  icp += o.icp;
  reprojection += o.reprojection;
  depth_time += o.depth_time;
  covisibility += o.covisibility;
  total += o.total;
  evaluation += o.evaluation;
  return *this;
}

FeatureOptions OdometryOptions::IntensityFeatureOptions() const {
  FeatureOptions f = features;
  f.detector = mode == OdometryMode::kOrb ? DetectorKind::kOrb : DetectorKind::kSift;
  return f;
}

}  // namespace cairn
