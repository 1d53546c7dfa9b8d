#include "cairn/evaluation/depth_error.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "cairn/graph/error.h"

namespace cairn::evaluation {

void DepthErrorHistogram::Add(double error_m) {
  const double um = std::abs(error_m) * 1e6;
  sum_sq_ += error_m * error_m;
  sum_abs_ += std::abs(error_m);
  ++count_;
  max_ = std::max(max_, std::abs(error_m));
  const std::size_t bin = um >= static_cast<double>(kBins) ? kBins : static_cast<std::size_t>(um);
  ++hist_[bin];
}

double DepthErrorHistogram::RmsMm() const {
  return count_ ? std::sqrt(sum_sq_ / count_) * 1e3 : 0.0;
}
double DepthErrorHistogram::MeanMm() const { return count_ ? sum_abs_ / count_ * 1e3 : 0.0; }
double DepthErrorHistogram::MaxMm() const { return max_ * 1e3; }

double DepthErrorHistogram::PercentileMm(double p) const {
  if (count_ == 0) return 0.0;
  const double target = p * static_cast<double>(count_);
  double seen = 0.0;
  for (std::size_t b = 0; b <= kBins; ++b) {
    seen += static_cast<double>(hist_[b]);
    if (seen >= target) return b == kBins ? MaxMm() : (static_cast<double>(b) + 0.5) * 1e-3;
  }
  return MaxMm();
}

void DepthErrorEvaluator::AddFrame(const cv::Mat& depth_m, const cv::Mat& valid,
                                   const cv::Mat& depth_truth_m, const cv::Mat& both_visible,
                                   bool mask_from_generator) {
  ++frames_;
  if (mask_from_generator) ++frames_with_mask_;
  for (int v = 0; v < both_visible.rows; ++v) {
    const float* d = depth_m.ptr<float>(v);
    const float* gt = depth_truth_m.ptr<float>(v);
    const unsigned char* ok = valid.ptr<unsigned char>(v);
    const unsigned char* vis = both_visible.ptr<unsigned char>(v);
    for (int u = 0; u < both_visible.cols; ++u) {
      if (vis[u]) ++visible_pixels_;
      if (!ok[u]) continue;
      ++valid_total_;
      if (vis[u])
        ++valid_visible_;
      else
        ++valid_outside_;
      if (gt[u] > 0.0f && std::isfinite(gt[u]))
        errors_.Add(static_cast<double>(d[u]) - gt[u]);
      else
        ++valid_without_truth_;
    }
  }
}

double DepthErrorEvaluator::ValidFraction() const {
  return visible_pixels_
             ? static_cast<double>(valid_visible_) / static_cast<double>(visible_pixels_)
             : 0.0;
}

void DepthErrorEvaluator::AppendJson(nlohmann::ordered_json& stats) const {
  stats["rms_mm"] = errors_.RmsMm();
  stats["p95_mm"] = errors_.PercentileMm(0.95);
  stats["mean_abs_mm"] = errors_.MeanMm();
  stats["max_mm"] = errors_.MaxMm();
  stats["valid_fraction"] = ValidFraction();
  stats["valid_pixels"] = valid_total_;
  stats["both_visible_pixels"] = visible_pixels_;
  stats["both_visible_source"] = frames_with_mask_ == frames_ ? "projector_visible"
                                 : frames_with_mask_ == 0     ? "depth_gt z-buffer"
                                                              : "mixed";
  stats["valid_outside_both_visible"] = valid_outside_;
  stats["valid_without_ground_truth"] = valid_without_truth_;
}

cv::Mat BothVisibleMask(const std::string& dir, const std::string& stamp,
                        const cv::Mat& depth_truth_m, const ProjectorCalibration& calibration,
                        bool* from_generator) {
  namespace fs = std::filesystem;
  const fs::path mask_path = fs::path(dir) / "projector_visible" / (stamp + ".png");
  *from_generator = fs::exists(mask_path);
  if (!*from_generator) return ProjectorVisibilityFromDepth(depth_truth_m, calibration);
  cv::Mat visible = cv::imread(mask_path.string(), cv::IMREAD_GRAYSCALE);
  if (visible.empty() || visible.size() != depth_truth_m.size())
    throw InputError(mask_path.string() + ": unreadable or not the size of the fringe images");
  return visible;
}

}  // namespace cairn::evaluation
