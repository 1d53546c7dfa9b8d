#pragma once
// Trajectory pictures shared by the subcommands (eval ate, demo).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/evaluation/trajectory_metrics.h"
#include "cairn/graph/trajectory.h"

namespace cairn::evaluation {

// Inserts NaN breaks where consecutive stamps are more than `factor` median intervals apart
// (as the TUM tools' plot_traj does), so that tracking gaps are not drawn as straight jumps.
std::vector<Eigen::Vector2d> WithGaps(const std::vector<double>& stamps,
                                      const std::vector<Eigen::Vector2d>& points, double factor);

// Top view (the two axes of largest ground-truth extent) of the ground truth and the aligned
// estimate, with the error of every matched pair, as a self-contained SVG at `path`.
// `description` goes into the subtitle (e.g. "est.txt vs gt.txt").
void WriteAtePlot(const Trajectory& groundtruth, const Trajectory& estimate, const AteResult& ate,
                  double scale, const std::string& description, const std::string& path);
// The same picture as an SVG document string (for embedding, e.g. in `cairn report`).
std::string RenderAtePlot(const Trajectory& groundtruth, const Trajectory& estimate,
                          const AteResult& ate, double scale, const std::string& description);

}  // namespace cairn::evaluation
