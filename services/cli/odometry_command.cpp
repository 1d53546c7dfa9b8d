// cairn odometry --tum DIR -o TRAJ.txt [--intrinsics fr1|fr2|fr3|ros-default|FILE]
//   [--mode sift|orb|dsig] [--keyframes-out KF.txt] [--graph-out GRAPH.g2o] [--stats-json FILE]
//   [--frames-json FILE]: runs the frontend (evaluation::RunOdometry) over a TUM-layout folder and
// writes a pose for every frame (TUM format), the keyframe trajectory and the keyframe pose graph.
// By default the keyframes form a covisibility graph kept optimised (LocalMapper); --chain: each
// keyframe registered to its predecessor only, nothing optimised.

#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cairn/backend/optimizer.h"
#include "cairn/evaluation/odometry_run.h"
#include "cairn/frontend/keyframe_graph.h"
#include "cairn/frontend/tum_rgbd_source.h"
#include "cairn/frontend/visual_odometry.h"
#include "cairn/graph/checked_output_file.h"
#include "cairn/graph/error.h"
#include "cairn/graph/g2o_io.h"
#include "cairn/graph/pose_graph.h"
#include "cairn/graph/trajectory.h"
#include "cli/commands.h"
#include "cli/terminal.h"

namespace cairn::cli {
namespace {

using nlohmann::json;

struct OdometryArgs {
  std::string tum;
  std::string out;
  std::string intrinsics;
  std::string mode = "sift";
  std::string keyframes_out;
  std::string graph_out;
  std::string stats_json;
  std::string frames_json;
  std::size_t max_frames = 0;
  bool single_keypoints = false;
  bool cluster_registration = false;
  double detection_scale = 0;  // 0: the mode's (OdometryOptions::ForMode)
  int icp_stride = 4;
  bool chain = false;
  bool no_icp = false;
  bool no_reprojection = false;
  bool depth_time_compensation = false;
  std::string graph_loss = "none";
  int window = 0;  // 0: CovisibilityOptions' default
  bool quiet = false;
};

void RunOdometry(const OdometryArgs& args) {
  TumRgbdOptions source_options;
  source_options.intrinsics = args.intrinsics;
  TumRgbdSource source(args.tum, source_options);
  OdometryOptions options =
      OdometryOptions::ForMode(*OdometryModeFromString(args.mode));  // --mode: IsMember
  options.use_clusters = !args.single_keypoints;
  options.register_with_clusters = args.cluster_registration;
  if (args.detection_scale > 0) options.features.detection_scale = args.detection_scale;
  options.icp_pixel_stride = args.icp_stride;
  if (args.window > 0) options.covisibility.window_keyframes = args.window;
  if (args.chain) options.covisibility.window_keyframes = 1;
  if (args.no_icp) options.refine_with_icp = false;
  if (args.no_reprojection) options.refine_with_reprojection = false;
  if (args.depth_time_compensation) options.compensate_depth_time = true;
  VisualOdometry odometry(options);
  evaluation::OdometryRunOptions run_options;
  run_options.max_frames = args.max_frames;
  if (!args.chain) {
    LocalMapperOptions mapper;
    mapper.optimizer.solver.loss_by_kind[static_cast<std::size_t>(ConstraintKind::kOdometry)] =
        *RobustLossFromString(args.graph_loss);  // --graph-loss: checked by its validator
    run_options.local_map = mapper;
  }
  if (!args.quiet && StderrIsTerminal()) {
    run_options.progress = [](std::size_t done, std::size_t total, const OdometryFrameResult& r,
                              std::size_t keyframes) {
      std::ostringstream line;
      line << ProgressBar("odometry", done, total) << "  " << keyframes << " keyframes  "
           << static_cast<int>(r.times.total) << " ms/frame";
      ProgressLine(line.str());
    };
  }
  std::optional<CheckedOutputFile> frames_file;
  if (!args.frames_json.empty()) {
    frames_file.emplace(args.frames_json);
    run_options.on_frame = [&frames_file](std::size_t index, const OdometryFrameResult& r) {
      frames_file->stream() << evaluation::FrameJson(index, r).dump() << "\n";
    };
  }
  const evaluation::OdometryRun run = evaluation::RunOdometry(source, odometry, run_options);
  if (frames_file) frames_file->Close();
  if (run_options.progress) EndProgress();
  const Trajectory& trajectory = run.trajectory;
  const evaluation::OdometryStats& stats = run.stats;
  const double seconds = run.seconds;

  WriteTumTrajectory(args.out, trajectory);
  const auto& keyframes = odometry.Keyframes();
  if (!args.keyframes_out.empty()) {
    WriteTumTrajectory(args.keyframes_out, KeyframeTrajectory(keyframes));
  }
  if (!args.graph_out.empty()) WriteG2o(args.graph_out, KeyframeGraph(keyframes));

  const double n = static_cast<double>(trajectory.size());
  if (!args.stats_json.empty()) {
    json json_stats = stats.Json(keyframes.size(), args.mode, source.IntrinsicsSource(), seconds,
                                 options.use_clusters);
    if (run.local_map)
      json_stats["local_map"] = {
          {"window_keyframes", options.covisibility.window_keyframes},
          {"updates", run.local_map->updates},
          {"unusable_updates", run.local_map->unusable_updates},
          {"covisibility_constraints", run.local_map->covisibility_constraints},
          {"optimizer_ms_per_frame", 1000.0 * run.local_map->seconds / n}};
    CheckedOutputFile file(args.stats_json);
    file.stream() << json_stats.dump(2) << "\n";
    file.Close();
  }
  if (!args.quiet)
    std::cout << "odometry: " << trajectory.size() << " frames, " << keyframes.size()
              << " keyframes, "
              << (run.local_map ? std::to_string(run.local_map->covisibility_constraints) +
                                      " covisibility constraints, "
                                : std::string())
              << stats.fallbacks() << " fallbacks, " << static_cast<int>(1000.0 * seconds / n)
              << " ms/frame (" << args.mode << ") -> " << args.out << "\n";
}

}  // namespace

void AddOdometryCommand(CLI::App& app) {
  auto args = std::make_shared<OdometryArgs>();
  CLI::App* cmd = app.add_subcommand(
      "odometry",
      "Visual odometry over a TUM RGB-D folder: landmark clusters, RANSAC, ICP, keyframes");
  cmd->add_option("--tum", args->tum,
                  "TUM-layout folder (rgb.txt, depth.txt; `cairn synth` output)")
      ->required();
  cmd->add_option("-o,--out", args->out, "Trajectory of every frame (TUM format)")->required();
  cmd->add_option(
      "--intrinsics", args->intrinsics,
      "fr1, fr2, fr3, ros-default or a camera.json (default: the folder's camera.json or "
      "guessed from its name)");
  cmd->add_option("--mode", args->mode,
                  "sift (the seed), orb (fast) or dsig (range only, for dark scenes)")
      ->capture_default_str()
      ->check(CLI::IsMember({"sift", "orb", "dsig"}));
  cmd->add_option("--keyframes-out", args->keyframes_out, "Keyframe trajectory (TUM format)");
  cmd->add_option("--graph-out", args->graph_out, "Keyframe pose graph (g2o) for `cairn optimize`");
  cmd->add_option("--stats-json", args->stats_json, "Counts and per-stage timings as JSON");
  cmd->add_option(
      "--frames-json", args->frames_json,
      "Every frame's registration, matches, inliers, flags and stage times (JSON lines)");
  cmd->add_option("--max-frames", args->max_frames, "Stop after N frames (0 = all)");
  cmd->add_flag("--single-keypoints", args->single_keypoints,
                "No landmark clusters at all (faster): register with individual keypoints");
  cmd->add_flag(
      "--cluster-registration", args->cluster_registration,
      "Register with the cluster matches only, as seed 000 does (default: every keypoint)");
  cmd->add_option("--detection-scale", args->detection_scale,
                  "Detect keypoints on the image resized by this factor (0.5: 4x faster SIFT; "
                  "default: 1 for sift, 0.5 for orb)")
      ->check(CLI::Range(0.1, 1.0));
  cmd->add_option("--icp-stride", args->icp_stride,
                  "ICP uses every n-th depth pixel (rows and columns)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--chain", args->chain,
                "Keyframes as a chain, each registered to its predecessor only, no optimisation "
                "(frame-to-keyframe odometry; default: the covisibility window, optimised)");
  cmd->add_flag("--no-icp", args->no_icp,
                "The RANSAC poses as they are, no ICP refinement (to see what ICP adds)");
  cmd->add_flag("--depth-time-compensation", args->depth_time_compensation,
                "Move each depth image to its colour image's capture time (depth.txt's stamps) "
                "with the last inter-frame motion (off by default)");
  cmd->add_flag("--no-reprojection", args->no_reprojection,
                "No refinement on the keypoints' reprojection errors after ICP (to see what it "
                "adds)");
  cmd->add_option("--graph-loss", args->graph_loss,
                  "Robust loss on the keyframe graph's constraints: none, huber[:S], cauchy[:S] "
                  "(S in standard deviations of the registrations' information)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& text) {
            return RobustLossFromString(text) ? std::string()
                                              : "'" + text +
                                                    "' is not a loss (none, huber[:S], "
                                                    "cauchy[:S], S > 0)";
          },
          "LOSS"));
  cmd->add_option("--window", args->window,
                  "Keyframes in the covisibility window, the predecessor included (default 6)")
      ->check(CLI::Range(1, 64));
  cmd->add_flag("--quiet,-q", args->quiet, "No progress and no summary");
  cmd->callback([args]() { RunOdometry(*args); });
}

}  // namespace cairn::cli
