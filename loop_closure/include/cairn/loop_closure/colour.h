#pragma once
// Colours of landmark faces and how far apart two of them are (seed 003 Sect. 2.3: Euclidean
// distance in RGB; its Sect. 4: a perceptually uniform space, CIELab).
#include <optional>
#include <string>

#include <Eigen/Core>

namespace cairn {

/// How two face colours are compared.
enum class ColourMetric {
  kRgb,  // Euclidean distance of sRGB in [0, 1]^3, divided by sqrt(3) (black to white = 1)
  kLab,  // CIE76 Delta E in CIELab (D65), divided by 100 (black to white = 1), at most 1
};
const char* ToString(ColourMetric metric);                                    // "rgb", "lab"
std::optional<ColourMetric> ColourMetricFromString(const std::string& text);  // nullopt: unknown

/// sRGB (gamma-encoded, each in [0, 1], R G B order) to CIELab under D65: L in [0, 100], a and b
/// roughly in [-128, 128]. OpenCV's conversion (cv::COLOR_RGB2Lab on 32-bit floats).
Eigen::Vector3d SrgbToLab(const Eigen::Vector3d& rgb);

/// CIE76 colour difference: the Euclidean distance between two CIELab colours.
double DeltaE76(const Eigen::Vector3d& lab_a, const Eigen::Vector3d& lab_b);

/// The disparity of two sRGB colours (each in [0, 1]) under `metric`, in [0, 1]; 0 for equal
/// colours, symmetric.
double ColourDisparity(const Eigen::Vector3d& rgb_a, const Eigen::Vector3d& rgb_b,
                       ColourMetric metric);

}  // namespace cairn
