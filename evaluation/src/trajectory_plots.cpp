#include "cairn/evaluation/trajectory_plots.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>

#include "cairn/evaluation/svg_plot.h"

namespace cairn::evaluation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

// The top-view plot that WriteAtePlot and RenderAtePlot output (defined below).
SvgPlot AtePlot(const Trajectory& groundtruth, const Trajectory& estimate, const AteResult& ate,
                double scale, const std::string& description);

}  // namespace

// Inserts NaN breaks where consecutive stamps are more than `factor` median intervals apart
// (as the TUM tools' plot_traj does), so that tracking gaps are not drawn as straight jumps.
std::vector<Eigen::Vector2d> WithGaps(const std::vector<double>& stamps,
                                      const std::vector<Eigen::Vector2d>& points, double factor) {
  std::vector<Eigen::Vector2d> out;
  if (points.empty()) return out;
  std::vector<double> dt;
  for (std::size_t k = 1; k < stamps.size(); ++k) dt.push_back(stamps[k] - stamps[k - 1]);
  double median = 0.0;
  if (!dt.empty()) {
    std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
    median = dt[dt.size() / 2];
  }
  out.reserve(points.size() + 16);
  out.push_back(points[0]);
  for (std::size_t k = 1; k < points.size(); ++k) {
    if (median > 0.0 && stamps[k] - stamps[k - 1] > factor * median) {
      out.emplace_back(kNaN, kNaN);
    }
    out.push_back(points[k]);
  }
  return out;
}

void WriteAtePlot(const Trajectory& groundtruth, const Trajectory& estimate, const AteResult& ate,
                  double scale, const std::string& description, const std::string& path) {
  AtePlot(groundtruth, estimate, ate, scale, description).Write(path);
}

std::string RenderAtePlot(const Trajectory& groundtruth, const Trajectory& estimate,
                          const AteResult& ate, double scale, const std::string& description) {
  return AtePlot(groundtruth, estimate, ate, scale, description).Render();
}

namespace {

SvgPlot AtePlot(const Trajectory& groundtruth, const Trajectory& estimate, const AteResult& ate,
                double scale, const std::string& description) {
  // Top view: the two axes along which the ground truth extends most, in x, y, z order.
  std::array<double, 3> extent{};
  {
    Eigen::Vector3d lo = groundtruth.front().T_world_body.translation;
    Eigen::Vector3d hi = lo;
    for (const StampedPose& p : groundtruth) {
      lo = lo.cwiseMin(p.T_world_body.translation);
      hi = hi.cwiseMax(p.T_world_body.translation);
    }
    for (int k = 0; k < 3; ++k) extent[static_cast<std::size_t>(k)] = hi[k] - lo[k];
  }
  int drop = 0;  // the axis with the smallest extent is not shown
  for (int k = 1; k < 3; ++k) {
    if (extent[static_cast<std::size_t>(k)] < extent[static_cast<std::size_t>(drop)]) drop = k;
  }
  const int ax = drop == 0 ? 1 : 0;
  const int ay = drop == 2 ? 1 : 2;
  const char* names = "xyz";
  auto project = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(p[ax], p[ay]); };

  std::vector<double> gt_stamps;
  std::vector<Eigen::Vector2d> gt_points;
  for (const StampedPose& p : groundtruth) {
    gt_stamps.push_back(p.timestamp);
    gt_points.push_back(project(p.T_world_body.translation));
  }
  // The whole estimate, scaled and aligned (not only the matched poses).
  std::vector<double> est_stamps;
  std::vector<Eigen::Vector2d> est_points;
  for (const StampedPose& p : estimate) {
    est_stamps.push_back(p.timestamp);
    est_points.push_back(project(ate.T_gt_est * (scale * p.T_world_body.translation)));
  }
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segments;
  for (std::size_t k = 0; k < ate.errors.size(); ++k) {
    segments.emplace_back(project(ate.matched_groundtruth[k].T_world_body.translation),
                          project(ate.aligned_estimate[k].T_world_body.translation));
  }

  SvgPlot plot(960, 780);
  plot.SetTitle("Absolute trajectory error: RMSE " + Fixed(ate.error.rmse, 4) + " m (" +
                std::to_string(ate.error.count) + " pairs)");
  plot.SetSubtitle(description + " | mean " + Fixed(ate.error.mean, 4) + " m, median " +
                   Fixed(ate.error.median, 4) + " m, max " + Fixed(ate.error.max, 4) +
                   " m | top view, rigid alignment");
  plot.SetXLabel(std::string(1, names[ax]) + " [m]");
  plot.SetYLabel(std::string(1, names[ay]) + " [m]");
  plot.SetEqualAspect(true);
  plot.AddSegments(std::move(segments), {"#d62728", 0.8, 0.55, false}, "error (matched pairs)");
  plot.AddLine(WithGaps(gt_stamps, gt_points, 2.0), {"#222222", 1.6, 1.0, false}, "ground truth");
  plot.AddLine(WithGaps(est_stamps, est_points, 2.0), {"#1f77b4", 1.4, 0.95, false},
               "estimate (aligned)");
  plot.AddMarker(gt_points.front(), 4.5, {"#2ca02c", 1.0, 1.0, false}, "ground-truth start");
  return plot;
}

}  // namespace

}  // namespace cairn::evaluation
