#include "cairn/evaluation/trajectory_evaluation.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <vector>

#include <Eigen/Core>

#include "cairn/evaluation/svg_plot.h"
#include "cairn/evaluation/trajectory_plots.h"
#include "cairn/graph/error.h"

namespace cairn::evaluation {
namespace {

using nlohmann::json;

std::string Fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

json StatisticsJson(const ErrorStatistics& s) {
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std},     {"min", s.min},   {"max", s.max}};
}

}  // namespace

std::string RpePairingName(const RpeOptions& options) {
  return options.fixed_delta ? "delta " + Fixed(options.delta, 3) + " " + ToString(options.unit)
                             : std::string("all pairs");
}

json AteJson(const AteResult& ate, const AteOptions& options, const EvaluatedFiles& files) {
  const ErrorStatistics& e = ate.error;
  const Eigen::Matrix3d R = ate.T_gt_est.rotation_matrix();
  const Eigen::Quaterniond& q = ate.T_gt_est.rotation;
  const Eigen::Vector3d& t = ate.T_gt_est.translation;
  return {
      {"metric", "ate"},
      {"rule", "TUM rgbd_benchmark_tools evaluate_ate.py"},
      {"gt", files.groundtruth_path},
      {"est", files.estimate_path},
      {"gt_poses", files.groundtruth_poses},
      {"est_poses", files.estimate_poses},
      {"pairs", e.count},
      {"rmse", e.rmse},
      {"mean", e.mean},
      {"median", e.median},
      {"std", e.std},
      {"min", e.min},
      {"max", e.max},
      {"units", "m"},
      {"max_difference", options.max_difference},
      {"offset", options.offset},
      {"scale", options.scale},
      {"duplicate_stamps", files.duplicate_stamps},
      {"alignment",
       {{"description", "p_gt = R * (scale * p_est) + t"},
        {"rotation",
         {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
        {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
        {"translation", {t.x(), t.y(), t.z()}}}},
  };
}

json RpeJson(const RpeResult& rpe, const RpeOptions& options, const EvaluatedFiles& files) {
  const ErrorStatistics& t = rpe.translation;
  const ErrorStatistics& a = rpe.rotation_deg;
  return {
      {"metric", "rpe"},
      {"rule", "TUM rgbd_benchmark_tools evaluate_rpe.py"},
      {"gt", files.groundtruth_path},
      {"est", files.estimate_path},
      {"gt_poses", files.groundtruth_poses},
      {"est_poses", files.estimate_poses},
      {"pairs", rpe.pairs},
      {"trans_rmse", t.rmse},
      {"trans_mean", t.mean},
      {"trans_median", t.median},
      {"trans_std", t.std},
      {"trans_min", t.min},
      {"trans_max", t.max},
      {"rot_rmse_deg", a.rmse},
      {"rot_mean_deg", a.mean},
      {"rot_median_deg", a.median},
      {"rot_std_deg", a.std},
      {"rot_min_deg", a.min},
      {"rot_max_deg", a.max},
      {"delta", options.delta},
      {"delta_unit", ToString(options.unit)},
      {"fixed_delta", options.fixed_delta},
      {"max_pairs", options.max_pairs},
      {"offset", options.offset},
      {"scale", options.scale},
      {"duplicate_stamps", files.duplicate_stamps},
      {"translation", StatisticsJson(t)},
      {"rotation_deg", StatisticsJson(a)},
  };
}

void WriteJsonFile(const std::string& path, const json& document) {
  std::ofstream file(path);
  if (!file) throw InputError("cannot write JSON file '" + path + "'");
  file << document.dump(2) << "\n";
  file.flush();
  if (!file) throw InputError("error while writing JSON file '" + path + "'");
}

void WriteRpePlot(const RpeResult& rpe, const RpeOptions& options, const std::string& description,
                  const std::string& path) {
  const ErrorStatistics& t = rpe.translation;
  const ErrorStatistics& a = rpe.rotation_deg;
  // Error over time, in the order of the first pose of each pair.
  std::vector<std::size_t> order(rpe.pairs);
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return rpe.timestamps[x] < rpe.timestamps[y];
  });
  const double t0 = rpe.timestamps[order.front()];
  std::vector<double> stamps;
  std::vector<Eigen::Vector2d> points;
  for (std::size_t k : order) {
    stamps.push_back(rpe.timestamps[k]);
    points.emplace_back(rpe.timestamps[k] - t0, rpe.translation_errors[k]);
  }
  SvgPlot plot(960, 520);
  plot.SetTitle("Relative pose error: translational RMSE " + Fixed(t.rmse, 4) + " m, rotational " +
                Fixed(a.rmse, 3) + " deg (" + std::to_string(rpe.pairs) + " pairs)");
  plot.SetSubtitle(description + " | " + RpePairingName(options));
  plot.SetXLabel("time since first pair [s] (t0 = " + Fixed(t0, 3) + ")");
  plot.SetYLabel("translational error [m]");
  plot.SetIncludeZeroY(true);
  plot.AddLine(WithGaps(stamps, points, 5.0), {"#1f77b4", 1.3, 1.0, false},
               "translational error per pair");
  plot.AddHorizontalLine(t.rmse, {"#d62728", 1.4, 0.9, true}, "RMSE " + Fixed(t.rmse, 4) + " m");
  plot.AddHorizontalLine(t.mean, {"#2ca02c", 1.4, 0.9, true}, "mean " + Fixed(t.mean, 4) + " m");
  plot.Write(path);
}

}  // namespace cairn::evaluation
