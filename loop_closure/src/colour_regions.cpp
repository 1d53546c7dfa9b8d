#include "cairn/loop_closure/colour_regions.h"

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "cairn/graph/error.h"

namespace cairn {

const char* ToString(RegionColourSpace space) {
  switch (space) {
    case RegionColourSpace::kRgb:
      return "rgb";
    case RegionColourSpace::kChroma:
      return "chroma";
  }
  return "?";
}

std::optional<RegionColourSpace> RegionColourSpaceFromString(const std::string& text) {
  if (text == "rgb") return RegionColourSpace::kRgb;
  if (text == "chroma") return RegionColourSpace::kChroma;
  return std::nullopt;
}

namespace {

void CheckOptions(const ColourRegionOptions& o) {
  auto fail = [](const std::string& what) { throw InputError("colour regions: " + what); };
  if (!(o.intensity_weight >= 0.0 && o.intensity_weight <= 1.0))
    fail("intensity_weight must be in [0, 1]");
  if (!(o.working_scale > 0.0 && o.working_scale <= 1.0)) fail("working_scale must be in (0, 1]");
  if (!(o.blur_sigma_px >= 0.0 && std::isfinite(o.blur_sigma_px)))
    fail("blur_sigma_px must be >= 0");
  if (!(o.edge_threshold > 0.0 && std::isfinite(o.edge_threshold)))
    fail("edge_threshold must be > 0");
  if (!(o.min_area_fraction >= 0.0 && o.min_area_fraction < 1.0))
    fail("min_area_fraction must be in [0, 1)");
}

// The channels whose gradients count, CV_32F, each in grey levels (0-255).
std::vector<cv::Mat> GradientChannels(const cv::Mat& image, const ColourRegionOptions& o) {
  std::vector<cv::Mat> channels;
  if (image.channels() == 1) {
    channels.emplace_back();
    image.convertTo(channels.back(), CV_32F);
    return channels;
  }
  if (o.colour_space == RegionColourSpace::kRgb) {
    cv::Mat f;
    image.convertTo(f, CV_32F);
    cv::split(f, channels);
    return channels;
  }
  // 8-bit Lab: L scaled to 0-255, a and b offset by 128 (one unit each).
  cv::Mat lab, f;
  cv::cvtColor(image, lab, cv::COLOR_BGR2Lab);
  lab.convertTo(f, CV_32F);
  cv::split(f, channels);
  channels[0] *= o.intensity_weight;
  return channels;
}

}  // namespace

ColourRegions SegmentColourRegions(const cv::Mat& image, const ColourRegionOptions& options) {
  CheckOptions(options);
  if (image.empty()) throw InputError("colour regions: empty image");
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
    throw InputError("colour regions: the image must be CV_8UC3 (BGR) or CV_8UC1");

  cv::Mat work = image;
  if (options.working_scale < 1.0)
    cv::resize(image, work, cv::Size(), options.working_scale, options.working_scale,
               cv::INTER_AREA);
  if (options.blur_sigma_px > 0.0)
    cv::GaussianBlur(work, work, cv::Size(), options.blur_sigma_px, options.blur_sigma_px,
                     cv::BORDER_REPLICATE);

  cv::Mat edge_strength(work.size(), CV_32F, cv::Scalar(0));
  cv::Mat gx, gy, magnitude;
  for (const cv::Mat& channel : GradientChannels(work, options)) {
    cv::Sobel(channel, gx, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
    cv::Sobel(channel, gy, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
    cv::magnitude(gx, gy, magnitude);
    cv::max(edge_strength, magnitude, edge_strength);
  }
  // Inverted boundary image: regions are foreground.
  const cv::Mat inside = edge_strength < options.edge_threshold;

  cv::Mat components, stats, centroids;
  const int n = cv::connectedComponentsWithStats(inside, components, stats, centroids, 4, CV_32S);
  // The boundary band is as wide as the smoothing: every component, the small ones too, grows
  // back into it along the colour image (watershed), so that a region reaches the edge it stands
  // for and a small object between two regions stays apart from both.
  cv::Mat work_bgr = work;
  if (work.channels() == 1) cv::cvtColor(work, work_bgr, cv::COLOR_GRAY2BGR);
  cv::watershed(work_bgr, components);
  // ... but no farther than the smoothing reaches: an area without a component of its own (too
  // textured, say) stays outside every region instead of being flooded by a neighbour.
  cv::Mat distance;
  cv::distanceTransform(~inside, distance, cv::DIST_L2, 3);
  const float reach = static_cast<float>(std::max(1.0, 2.0 * options.blur_sigma_px));
  components.setTo(0, distance > reach);
  const double min_area =
      options.min_area_fraction * static_cast<double>(work.rows) * static_cast<double>(work.cols);
  ColourRegions regions;
  std::vector<int> relabel(static_cast<std::size_t>(std::max(n, 1)), 0);
  for (int k = 1; k < n; ++k) {
    if (stats.at<int>(k, cv::CC_STAT_AREA) < min_area) {
      ++regions.dropped_small;
      continue;
    }
    relabel[static_cast<std::size_t>(k)] = ++regions.count;
  }
  for (int v = 0; v < components.rows; ++v) {
    int* row = components.ptr<int>(v);
    for (int u = 0; u < components.cols; ++u)
      row[u] = row[u] > 0 ? relabel[static_cast<std::size_t>(row[u])] : 0;  // -1: watershed line
  }
  if (components.size() != image.size())
    cv::resize(components, regions.labels, image.size(), 0, 0, cv::INTER_NEAREST);
  else
    regions.labels = components;
  return regions;
}

}  // namespace cairn
