// cairn odometry --tum DIR -o TRAJ.txt [--intrinsics fr1|fr2|fr3|ros-default|FILE] [--mode sift|orb]
//                [--keyframes-out KF.txt] [--graph-out GRAPH.g2o] [--stats-json FILE]:
// runs the frontend (frontend/visual_odometry.h) over a TUM-layout folder and writes a pose for every
// frame (TUM format), the keyframe trajectory and the keyframe pose graph.

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cairn/frontend/tum_rgbd_source.h"
#include "cairn/frontend/visual_odometry.h"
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
  std::size_t max_frames = 0;
  bool single_keypoints = false;
  bool cluster_registration = false;
  double detection_scale = 1.0;
  int icp_stride = 4;
  bool quiet = false;
};

json StageTimesJson(const OdometryStageTimes& t, double frames) {
  const double n = frames > 0 ? frames : 1.0;
  return json{{"detect_intensity", t.detect_intensity / n}, {"detect_depth", t.detect_depth / n},
              {"cluster", t.cluster / n},  {"match", t.match / n},
              {"ransac", t.ransac / n},    {"icp", t.icp / n},
              {"total", t.total / n},      {"evaluation", t.evaluation / n}};
}

PoseGraph3 KeyframeGraph(const std::vector<OdometryKeyframe>& keyframes) {
  PoseGraph3 graph;
  for (const OdometryKeyframe& kf : keyframes) {
    graph.vertices[kf.id] = kf.T_world_camera;
    if (kf.constraint_from_previous) graph.constraints.push_back(*kf.constraint_from_previous);
  }
  if (!keyframes.empty()) graph.fixed.insert(keyframes.front().id);
  return graph;
}

void RunOdometry(const OdometryArgs& args) {
  TumRgbdOptions source_options;
  source_options.intrinsics = args.intrinsics;
  TumRgbdSource source(args.tum, source_options);
  OdometryOptions options;
  options.mode = ParseOdometryMode(args.mode);
  options.use_clusters = !args.single_keypoints;
  options.register_with_clusters = args.cluster_registration;
  options.features.detection_scale = args.detection_scale;
  options.icp_pixel_stride = args.icp_stride;
  VisualOdometry odometry(options);

  const std::size_t total =
      args.max_frames > 0 ? std::min(args.max_frames, source.Size()) : source.Size();
  const bool draw = !args.quiet && StderrIsTerminal();
  Trajectory trajectory;
  OdometryStageTimes times;
  long clusters = 0, matched_clusters = 0, kept = 0, dropped = 0, fallbacks = 0, degenerate = 0;
  long single_keypoint_frames = 0, dsig_frames = 0;
  json fallback_list = json::array();
  RecallCounts cluster_recall, keypoint_recall;
  bool has_recall = false;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < total; ++i) {
    const Frame frame = source.Load(i);
    const OdometryFrameResult r = odometry.Process(frame);
    trajectory.push_back({r.timestamp, r.T_world_camera});
    times += r.times;
    clusters += r.clusters;
    matched_clusters += r.matched_clusters;
    kept += r.clustering.keypoints_kept;
    dropped += r.clustering.keypoints_dropped;
    degenerate += r.degenerate ? 1 : 0;
    single_keypoint_frames += r.single_keypoints ? 1 : 0;
    dsig_frames += r.used_dsig ? 1 : 0;
    if (r.cluster_recall) cluster_recall += *r.cluster_recall, has_recall = true;
    if (r.keypoint_recall) keypoint_recall += *r.keypoint_recall, has_recall = true;
    if (!r.fallback_reason.empty()) {
      ++fallbacks;
      fallback_list.push_back({{"frame", i}, {"registration", RegistrationName(r.registration)},
                               {"reason", r.fallback_reason}});
    }
    if (draw) {
      std::ostringstream line;
      const int width = 30;
      const int filled = static_cast<int>(width * (i + 1) / total);
      line << "odometry [" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
           << i + 1 << "/" << total << "  " << odometry.Keyframes().size() << " keyframes  "
           << static_cast<int>(r.times.total) << " ms/frame";
      ProgressLine(line.str());
    }
  }
  if (draw) EndProgress();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() -
      times.evaluation / 1000.0;
  if (trajectory.empty()) throw InputError(args.tum + ": no frames");

  WriteTumTrajectory(args.out, trajectory);
  const auto& keyframes = odometry.Keyframes();
  if (!args.keyframes_out.empty()) {
    Trajectory kf_trajectory;
    for (const OdometryKeyframe& kf : keyframes) kf_trajectory.push_back({kf.timestamp, kf.T_world_camera});
    WriteTumTrajectory(args.keyframes_out, kf_trajectory);
  }
  if (!args.graph_out.empty()) WriteG2o(args.graph_out, KeyframeGraph(keyframes));

  const double n = static_cast<double>(trajectory.size());
  if (!args.stats_json.empty()) {
    json stats{{"frames", trajectory.size()},
               {"keyframes", keyframes.size()},
               {"mode", args.mode},
               {"clusters_per_frame", clusters / n},
               {"matched_clusters", matched_clusters},
               {"matched_clusters_per_frame", matched_clusters / n},
               {"keypoints_kept", kept},
               {"keypoints_dropped", dropped},
               {"fallbacks", fallbacks},
               {"degenerate", degenerate},
               {"single_keypoint_frames", single_keypoint_frames},
               {"dsig_frames", dsig_frames},
               {"fallback_frames", fallback_list},
               {"ms_per_frame", 1000.0 * seconds / n},
               {"stage_ms_per_frame", StageTimesJson(times, n)},
               {"intrinsics", source.IntrinsicsSource()}};
    if (has_recall) {
      auto recall_json = [](const RecallCounts& c) {
        return json{{"in_overlap", c.in_overlap}, {"matched_correctly", c.matched_correctly},
                    {"matched_wrongly", c.matched_wrongly}, {"recall", c.Recall()}, {"precision", c.Precision()}};
      };
      if (options.use_clusters) {
        stats["cluster_recall"] = cluster_recall.Recall();
        stats["cluster_recall_counts"] = recall_json(cluster_recall);
      }
      stats["keypoint_recall"] = keypoint_recall.Recall();
      stats["keypoint_recall_counts"] = recall_json(keypoint_recall);
    }
    std::ofstream os(args.stats_json);
    if (!os) throw InputError("cannot write " + args.stats_json);
    os << stats.dump(2) << "\n";
  }
  if (!args.quiet)
    std::cout << "odometry: " << trajectory.size() << " frames, " << keyframes.size() << " keyframes, "
              << fallbacks << " fallbacks, " << static_cast<int>(1000.0 * seconds / n)
              << " ms/frame (" << args.mode << ") -> " << args.out << "\n";
}

}  // namespace

void AddOdometryCommand(CLI::App& app) {
  auto args = std::make_shared<OdometryArgs>();
  CLI::App* cmd = app.add_subcommand(
      "odometry", "Visual odometry over a TUM RGB-D folder: landmark clusters, RANSAC, ICP, keyframes");
  cmd->add_option("--tum", args->tum, "TUM-layout folder (rgb.txt, depth.txt; `cairn synth` output)")
      ->required();
  cmd->add_option("-o,--out", args->out, "Trajectory of every frame (TUM format)")->required();
  cmd->add_option("--intrinsics", args->intrinsics,
                  "fr1, fr2, fr3, ros-default or a camera.json (default: the folder's camera.json or "
                  "guessed from its name)");
  cmd->add_option("--mode", args->mode, "sift (the seed), orb (fast) or dsig (range only, for dark scenes)")->capture_default_str();
  cmd->add_option("--keyframes-out", args->keyframes_out, "Keyframe trajectory (TUM format)");
  cmd->add_option("--graph-out", args->graph_out, "Keyframe pose graph (g2o) for `cairn optimize`");
  cmd->add_option("--stats-json", args->stats_json, "Counts and per-stage timings as JSON");
  cmd->add_option("--max-frames", args->max_frames, "Stop after N frames (0 = all)");
  cmd->add_flag("--single-keypoints", args->single_keypoints,
                "No landmark clusters at all (faster): register with individual keypoints");
  cmd->add_flag("--cluster-registration", args->cluster_registration,
                "Register with the cluster matches only, as seed 000 does (default: every keypoint)");
  cmd->add_option("--detection-scale", args->detection_scale,
                  "Detect keypoints on the image resized by this factor (0.5: 4x faster SIFT)")
      ->check(CLI::Range(0.1, 1.0))
      ->capture_default_str();
  cmd->add_option("--icp-stride", args->icp_stride, "ICP uses every n-th depth pixel (rows and columns)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", args->quiet, "No progress and no summary");
  cmd->callback([args]() { RunOdometry(*args); });
}

}  // namespace cairn::cli
