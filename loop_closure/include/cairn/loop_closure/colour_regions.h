#pragma once
// Regions of similar colour in an image (seed 003 Sect. 2.2): the gradient magnitude of each
// colour channel (Sobel), their pixelwise maximum, a threshold giving the boundaries, the inverted
// boundary image's connected components, and a size threshold against small, movable objects.
// The components then grow back over the boundary band the smoothing widened (a watershed on the
// smoothed image, at most twice the smoothing's sigma), so that each region reaches its edge.
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace cairn {

/// The channels whose gradients bound the regions.
enum class RegionColourSpace {
  kRgb,     // the seed's: the B, G and R channels
  kChroma,  // CIELab's a and b, and L scaled by `intensity_weight` (seed 003 Sect. 4: a space that
            // separates colour from intensity, for shading and lighting changes)
};
const char* ToString(RegionColourSpace space);  // "rgb", "chroma"
std::optional<RegionColourSpace> RegionColourSpaceFromString(const std::string& text);

struct ColourRegionOptions {
  RegionColourSpace colour_space = RegionColourSpace::kRgb;
  // L's share in the chroma space's gradient, in [0, 1] (1 = L counts like a and b).
  double intensity_weight = 0.25;
  // The segmentation runs on the image resized by this factor, in (0, 1]; the labels come back at
  // full size.
  double working_scale = 0.25;
  // Gaussian smoothing before the gradients, pixels of the working image, >= 0 (0 = none): it keeps
  // surface texture finer than the faces from breaking them up.
  double blur_sigma_px = 1.5;
  // Boundary threshold on the largest channel's Sobel magnitude (3x3 kernel, channels in 0-255
  // grey levels, so a step of one grey level between neighbours gives 4), > 0.
  double edge_threshold = 20.0;
  // Regions smaller than this share of the image are dropped, in [0, 1).
  double min_area_fraction = 0.004;
};

struct ColourRegions {
  // CV_32SC1 at the input's size: region k in 1..count, 0 = boundary or a dropped region.
  cv::Mat labels;
  int count = 0;
  int dropped_small = 0;  // components below min_area_fraction
};

/// Segments a CV_8UC3 BGR image (or CV_8UC1 grey: one channel, the colour space ignored).
/// Throws InputError for an empty image, another type, or options out of range.
ColourRegions SegmentColourRegions(const cv::Mat& image, const ColourRegionOptions& options = {});

}  // namespace cairn
