#include "cairn/loop_closure/colour.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace cairn {

const char* ToString(ColourMetric metric) {
  switch (metric) {
    case ColourMetric::kRgb:
      return "rgb";
    case ColourMetric::kLab:
      return "lab";
  }
  return "?";
}

std::optional<ColourMetric> ColourMetricFromString(const std::string& text) {
  if (text == "rgb") return ColourMetric::kRgb;
  if (text == "lab") return ColourMetric::kLab;
  return std::nullopt;
}

Eigen::Vector3d SrgbToLab(const Eigen::Vector3d& rgb) {
  cv::Mat in(1, 1, CV_32FC3), out;
  in.at<cv::Vec3f>(0, 0) = cv::Vec3f(static_cast<float>(std::clamp(rgb.x(), 0.0, 1.0)),
                                     static_cast<float>(std::clamp(rgb.y(), 0.0, 1.0)),
                                     static_cast<float>(std::clamp(rgb.z(), 0.0, 1.0)));
  cv::cvtColor(in, out, cv::COLOR_RGB2Lab);
  const cv::Vec3f lab = out.at<cv::Vec3f>(0, 0);
  return Eigen::Vector3d(lab[0], lab[1], lab[2]);
}

double DeltaE76(const Eigen::Vector3d& lab_a, const Eigen::Vector3d& lab_b) {
  return (lab_a - lab_b).norm();
}

double ColourDisparity(const Eigen::Vector3d& rgb_a, const Eigen::Vector3d& rgb_b,
                       ColourMetric metric) {
  switch (metric) {
    case ColourMetric::kRgb:
      return std::min(1.0, (rgb_a - rgb_b).norm() / std::sqrt(3.0));
    case ColourMetric::kLab:
      return std::min(1.0, DeltaE76(SrgbToLab(rgb_a), SrgbToLab(rgb_b)) / 100.0);
  }
  return 1.0;
}

}  // namespace cairn
