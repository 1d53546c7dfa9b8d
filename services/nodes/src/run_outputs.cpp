#include "run_outputs.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "cairn/evaluation/report_model.h"
#include "cairn/evaluation/report_render.h"
#include "cairn/frontend/keyframe_graph.h"
#include "cairn/graph/error.h"
#include "cairn/graph/g2o_io.h"
#include "cairn/graph/ply_io.h"
#include "cairn/nodes/keyframe_map.h"

namespace cairn::nodes {
namespace {

namespace fs = std::filesystem;
using evaluation::FormatFixed;
using evaluation::kRunGraph;
using evaluation::kRunGroundTruth;
using evaluation::kRunKeyframes;
using evaluation::kRunStats;
using evaluation::kRunSummary;
using evaluation::kRunTrajectory;
using evaluation::LoadRun;
using evaluation::ReportOptions;
using evaluation::RunData;
using evaluation::WriteReportFiles;
using nlohmann::ordered_json;

void WriteJson(const fs::path& path, const nlohmann::ordered_json& value) {
  std::ofstream os(path);
  if (!os) throw InputError("cannot write '" + path.string() + "'");
  os << value.dump(2) << "\n";
  if (!os) throw InputError("error while writing '" + path.string() + "'");
}

// JSON null for NaN (what the report reads as absent), else the number.
ordered_json Number(double value) { return std::isfinite(value) ? ordered_json(value) : nullptr; }

}  // namespace

PipelineResult WriteRunFolder(const RunOutputInputs& in, double seconds) {
  const fs::path dir(in.out);
  const nodes::FrontendNode& frontend = *in.frontend;
  const auto& keyframes = frontend.odometry().Keyframes();
  std::map<VertexId, Pose3> optimised;
  for (const OptimizedPose& p : in.poses.poses)
    if (p.robot == in.robot) optimised[p.keyframe] = p.T_world_keyframe;

  PipelineResult result;
  result.out = in.out;
  result.frames = frontend.Frames().size();
  result.keyframes = keyframes.size();

  WriteTumTrajectory((dir / kRunTrajectory).string(),
                     nodes::FrameTrajectoryOn(frontend.Frames(), in.robot, in.poses));
  Trajectory keyframe_trajectory;
  PoseGraph3 graph = KeyframeGraph(keyframes);
  for (const OdometryKeyframe& kf : keyframes) {
    const auto it = optimised.find(kf.id);
    if (it == optimised.end()) continue;  // not placed by the backend: kept at the frontend's
    keyframe_trajectory.push_back({kf.timestamp, it->second});
    graph.vertices[kf.id] = it->second;
  }
  if (!keyframe_trajectory.empty())
    WriteTumTrajectory((dir / kRunKeyframes).string(), keyframe_trajectory);
  WriteG2o((dir / kRunGraph).string(), graph);
  if (in.groundtruth) WriteTumTrajectory((dir / kRunGroundTruth).string(), *in.groundtruth);

  nodes::MapReport map_report;
  const ColouredCloud map =
      nodes::BuildVoxelMap(frontend.KeyframeClouds(), in.poses, in.voxel_size, &map_report);
  WritePly((dir / "map.ply").string(), map, PlyFormat::kBinaryLittleEndian,
           {"Cairn map: " + std::to_string(map_report.keyframes) + " keyframes, " +
                std::to_string(map_report.input_points) + " depth samples, voxel " +
                FormatFixed(in.voxel_size, 3) + " m",
            "frame: world (map) frame of robot " + std::to_string(in.robot) + ", x y z in metres"});
  result.map_points = map.size();

  WriteJson(dir / kRunStats,
            in.stats->Json(keyframes.size(), in.mode, in.intrinsics, in.frontend_seconds, true));

  // The metrics come from the report's own loader, so summary.json and the report agree.
  std::optional<RunData> run;
  if (in.groundtruth) {
    run = LoadRun(in.out, ReportOptions{});
    result.ate_rmse = run->ate.error.rmse;
    if (run->rpe) {
      result.rpe_trans_rmse = run->rpe->translation.rmse;
      result.rpe_rot_rmse_deg = run->rpe->rotation_deg.rmse;
    }
  }
  const double n = result.frames > 0 ? static_cast<double>(result.frames) : 1.0;
  ordered_json summary{
      {"frames", result.frames},
      {"keyframes", result.keyframes},
      {"ate_rmse", result.ate_rmse ? Number(*result.ate_rmse) : nullptr},
      {"rpe_trans_rmse", result.rpe_trans_rmse ? Number(*result.rpe_trans_rmse) : nullptr},
      {"rpe_rot_rmse_deg", result.rpe_rot_rmse_deg ? Number(*result.rpe_rot_rmse_deg) : nullptr},
      {"seconds", seconds},
      {"ms_per_frame", 1000.0 * in.frontend_seconds / n},
      {"map_points", result.map_points},
      {"map_voxel_m", in.voxel_size}};
  for (const auto& [key, value] : in.summary_extra.items()) summary[key] = value;
  WriteJson(dir / kRunSummary, summary);

  if (run) {
    const RunData with_summary = LoadRun(in.out, ReportOptions{});
    WriteReportFiles({with_summary}, (dir / "report.html").string());
  }
  return result;
}

}  // namespace cairn::nodes
