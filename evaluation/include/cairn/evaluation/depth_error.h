#pragma once
// The error of decoded depth against the simulator's true depth, over a sequence:
// |decoded - truth| statistics over the valid decoded pixels with a true depth, and the valid
// fraction = valid decoded pixels / pixels seen by both camera and projector (projector shadows do
// not count against the decoder). Depths in metres, statistics in millimetres.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "cairn/frontend/structured_light.h"

namespace cairn::evaluation {

// |error| statistics with a 1 um histogram up to 1 m for the percentile (a sequence has too many
// pixels to keep every error).
class DepthErrorHistogram {
 public:
  void Add(double error_m);
  std::size_t count() const { return count_; }
  double RmsMm() const;
  double MeanMm() const;
  double MaxMm() const;
  // The p-quantile (p in [0, 1]) of |error|, mm: the centre of its 1 um bin (MaxMm beyond 1 m).
  double PercentileMm(double p) const;

 private:
  static constexpr std::size_t kBins = 1000000;
  std::vector<std::uint64_t> hist_ = std::vector<std::uint64_t>(kBins + 1, 0);
  double sum_sq_ = 0.0, sum_abs_ = 0.0, max_ = 0.0;
  std::size_t count_ = 0;
};

class DepthErrorEvaluator {
 public:
  // One frame with ground truth: decoded depth (CV_32FC1, m), its valid mask (CV_8UC1, non-zero =
  // valid), the true depth (CV_32FC1, m; 0 or not finite = none) and the pixels both camera and
  // projector see (CV_8UC1, non-zero = seen), all of one size. `mask_from_generator`: the mask
  // is the generator's own (BothVisibleMask), not the z-buffer estimate.
  void AddFrame(const cv::Mat& depth_m, const cv::Mat& valid, const cv::Mat& depth_truth_m,
                const cv::Mat& both_visible, bool mask_from_generator);

  std::size_t frames() const { return frames_; }
  const DepthErrorHistogram& errors() const { return errors_; }
  std::uint64_t both_visible_pixels() const { return visible_pixels_; }
  // Valid decoded pixels seen by both / pixels seen by both (0 without any).
  double ValidFraction() const;
  // Appends rms_mm, p95_mm, mean_abs_mm, max_mm, valid_fraction, valid_pixels,
  // both_visible_pixels, both_visible_source, valid_outside_both_visible and
  // valid_without_ground_truth, in that order.
  void AppendJson(nlohmann::ordered_json& stats) const;

 private:
  DepthErrorHistogram errors_;
  std::size_t frames_ = 0, frames_with_mask_ = 0;
  std::uint64_t visible_pixels_ = 0, valid_visible_ = 0, valid_total_ = 0, valid_outside_ = 0,
                valid_without_truth_ = 0;
};

// The pixels of frame `stamp` of the fringe sequence in `dir` that both camera and projector see:
// dir/projector_visible/<stamp>.png when the generator wrote it (*from_generator = true), else
// ProjectorVisibilityFromDepth(depth_truth_m, calibration). Throws InputError naming the mask
// file when it is unreadable or not of depth_truth_m's size.
cv::Mat BothVisibleMask(const std::string& dir, const std::string& stamp,
                        const cv::Mat& depth_truth_m, const ProjectorCalibration& calibration,
                        bool* from_generator);

}  // namespace cairn::evaluation
