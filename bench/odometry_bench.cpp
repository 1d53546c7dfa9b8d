// Frontend benchmarks, one JSON object per line on stdout:
//  - real frames (each TUM_DIR given; default: the shared fr1/xyz frames): ATE RMSE and RPE over
//    1 s (TUM rules) of the per-frame trajectory and milliseconds per frame, Cairn with its
//    covisibility graph (the default) and as a chain, side by side with OpenCV's RGB-D odometry
//    (contrib rgbd: RgbdOdometry, ICPOdometry, RgbdICPOdometry, frame to frame), each method on the
//    same frames in the same run;
//  - --synthetic N: N-frame traverse and loop with the kinect and structured-light models: the
//    accumulated position error against the distance travelled (no loop closure), keyframes,
//    fallbacks, cluster and keypoint recall.
//
//   cairn_odometry_bench [TUM_DIR ...] [--repeats N] [--synthetic N] [--no-real] [--only SUBSTRING]
//                        [--detection-scale S] [--icp-source-points N] [--icp-huber K]
//                        [--icp-boundary R]
//                        [--keyframe-min-matches N] [--flann-checks N]
//                        [--icp-depth-weighting 0|1] [--icp-tolerance T] [--icp-max-iterations N]
//                        [--synthetic-mode sift|orb|dsig]
//                        [--trajectory traverse|loop] [--sensor MODEL] [--per-frame FILE] [--cache
//                        DIR] [--trajectories DIR]
//
// --trajectories DIR (real): each method's trajectory of its median run, as a TUM file named
// SEQUENCE_METHOD.txt in DIR, for plotting or evaluating with other tools.
// --cache DIR (synthetic): the rendered frames (image, depth, validity, true pose; no object ids,
// so no recall and no per-frame clusters) are kept in DIR and read from there by later runs, for
// quick experiments on the drift. The reported figures come from runs without it.
// --per-frame FILE (synthetic): one JSON line per frame with its registration and its error against
// the truth relative to the keyframe it was registered to (translation mm, rotation deg, in the
// keyframe's camera frame), for finding where the drift comes from.
//
// Times are wall-clock and process CPU time per frame (median over the repeats); the cairn methods
// also report the per-stage wall times of OdometryStageTimes (mean per frame, from the median run).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/sequence.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/evaluation/recall_observer.h"
#include "cairn/evaluation/trajectory_metrics.h"
#include "cairn/frontend/tum_rgbd_source.h"
#include "cairn/frontend/visual_odometry.h"
#include "cairn/graph/trajectory.h"
#include "cairn/local_mapping/local_mapper.h"
#include "synthetic_bench_source.h"

namespace {

using Clock = std::chrono::steady_clock;

// Command-line overrides of the ICP options of the cairn methods (< 0: the default).
double g_icp_huber = -1, g_icp_boundary = -1;
int g_keyframe_min_matches = -1, g_flann_checks = -1, g_depth_weighting = -1,
    g_icp_max_iterations = -1;
double g_icp_tolerance = -1;   // > 0: both ICP convergence tolerances (metres and radians)
std::string g_synthetic_mode;  // non-empty: the odometry mode of the synthetic runs (default sift)
int g_min_cluster_keypoints = -1,
    g_regions_need_members = -1;  // >= 0: DepthClusterOptions overrides
int g_priority_features = -1, g_max_features = -1,
    g_priority_candidates = -1;  // >= 0: FeatureOptions
void ApplyOverrides(cairn::OdometryOptions* options) {
  if (g_priority_candidates >= 0) options->features.priority_candidates = g_priority_candidates;
  if (g_priority_features >= 0) options->features.priority_features = g_priority_features;
  if (g_max_features >= 0) options->features.max_features = g_max_features;
  if (g_min_cluster_keypoints > 0)
    options->clusters.min_cluster_keypoints = g_min_cluster_keypoints;
  if (g_regions_need_members >= 0)
    options->clusters.region_requires_depth_members = g_regions_need_members != 0;
  if (g_depth_weighting >= 0) options->icp.depth_noise_weighting = g_depth_weighting != 0;
  if (g_flann_checks > 0) options->registration_flann_checks = g_flann_checks;
  if (g_keyframe_min_matches >= 0) options->keyframe_min_matches = g_keyframe_min_matches;
  if (g_icp_huber >= 0) options->icp.huber_k = g_icp_huber;
  if (g_icp_max_iterations > 0) options->icp.max_iterations = g_icp_max_iterations;
  if (g_icp_tolerance > 0)
    options->icp.translation_tolerance_m = options->icp.rotation_tolerance_rad = g_icp_tolerance;
  if (g_icp_boundary >= 0) options->icp.boundary_ratio = g_icp_boundary;
}

struct RunResult {
  cairn::Trajectory trajectory;
  double ms_per_frame = 0;
  double cpu_ms_per_frame = 0;
  std::optional<cairn::OdometryStageTimes> stages;  // mean per frame (cairn only)
  int keyframes = -1;                               // cairn only
};

double CpuMilliseconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

nlohmann::json StagesJson(const cairn::OdometryStageTimes& t) {
  return {{"depth_time", t.depth_time},
          {"detect_intensity", t.detect_intensity},
          {"detect_depth", t.detect_depth},
          {"cluster", t.cluster},
          {"match", t.match},
          {"ransac", t.ransac},
          {"icp", t.icp},
          {"reprojection", t.reprojection},
          {"covisibility", t.covisibility},
          {"total", t.total},
          {"evaluation", t.evaluation}};
}

cairn::OdometryStageTimes Scaled(cairn::OdometryStageTimes t, double factor) {
  for (double* v : {&t.depth_time, &t.detect_intensity, &t.detect_depth, &t.cluster, &t.match,
                    &t.ransac, &t.icp, &t.reprojection, &t.covisibility, &t.total, &t.evaluation})
    *v *= factor;
  return t;
}

cairn::Pose3 PoseFromRt(const cv::Mat& Rt) {
  Eigen::Matrix4d m;
  cv::cv2eigen(Rt, m);
  return cairn::Pose3(Eigen::Quaterniond(m.topLeftCorner<3, 3>()).normalized(),
                      m.topRightCorner<3, 1>());
}

// OpenCV's odometry, frame to frame: Rt maps points of the source (current) frame into the
// destination (previous) frame when called as compute(current, previous).
RunResult RunOpenCv(const std::vector<cairn::Frame>& frames, cv::Ptr<cv::rgbd::Odometry> odometry) {
  RunResult r;
  const auto start = Clock::now();
  const double cpu_start = CpuMilliseconds();
  cairn::Pose3 T_world_camera;
  cv::Mat previous_grey, previous_depth;
  for (const cairn::Frame& f : frames) {
    cv::Mat grey, depth;
    cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
    depth = f.depth.clone();
    cv::patchNaNs(depth, 0);
    if (!previous_grey.empty()) {
      cv::Mat Rt;
      const bool ok =
          odometry->compute(grey, depth, cv::Mat(), previous_grey, previous_depth, cv::Mat(), Rt);
      if (ok) T_world_camera = T_world_camera * PoseFromRt(Rt);
    }
    r.trajectory.push_back({f.timestamp, T_world_camera});
    previous_grey = grey;
    previous_depth = depth;
  }
  r.ms_per_frame =
      std::chrono::duration<double, std::milli>(Clock::now() - start).count() / frames.size();
  r.cpu_ms_per_frame = (CpuMilliseconds() - cpu_start) / frames.size();
  return r;
}

// chain: each keyframe registered to its predecessor only (frame-to-keyframe odometry, as
// `cairn odometry --chain`); otherwise the covisibility window in the local mapper, the trajectory
// the final one on the optimised keyframes (`cairn odometry`'s default).
RunResult RunCairn(const std::vector<cairn::Frame>& frames, cairn::OdometryMode mode,
                   double detection_scale, int icp_source_points, bool chain) {
  cairn::OdometryOptions options = cairn::OdometryOptions::ForMode(mode);
  if (detection_scale > 0) options.features.detection_scale = detection_scale;
  if (icp_source_points >= 0) options.icp.max_source_points = icp_source_points;
  if (chain) options.covisibility.window_keyframes = 1;
  ApplyOverrides(&options);
  cairn::VisualOdometry odometry(options);
  std::optional<cairn::LocalMapper> mapper;
  if (!chain) mapper.emplace(odometry);
  RunResult r;
  cairn::OdometryStageTimes stages;
  const auto start = Clock::now();
  const double cpu_start = CpuMilliseconds();
  for (const cairn::Frame& f : frames) {
    const cairn::OdometryFrameResult out = mapper ? mapper->Process(f) : odometry.Process(f);
    stages += out.times;
    r.trajectory.push_back({out.timestamp, out.T_world_camera});
  }
  if (mapper) {
    mapper->Finish();
    r.trajectory = mapper->FinalTrajectory();
  }
  r.ms_per_frame =
      std::chrono::duration<double, std::milli>(Clock::now() - start).count() / frames.size();
  r.cpu_ms_per_frame = (CpuMilliseconds() - cpu_start) / frames.size();
  r.stages = Scaled(stages, 1.0 / static_cast<double>(frames.size()));
  r.keyframes = static_cast<int>(odometry.Keyframes().size());
  return r;
}

double PathLength(const cairn::Trajectory& t) {
  double length = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    length += (t[i].T_world_body.translation - t[i - 1].T_world_body.translation).norm();
  return length;
}

void WriteMat(std::ofstream& out, const cv::Mat& m) {
  const int header[3] = {m.type(), m.rows, m.cols};
  out.write(reinterpret_cast<const char*>(header), sizeof(header));
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  out.write(reinterpret_cast<const char*>(c.data),
            static_cast<std::streamsize>(c.total() * c.elemSize()));
}

cv::Mat ReadMat(std::ifstream& in) {
  int header[3] = {0, 0, 0};
  in.read(reinterpret_cast<char*>(header), sizeof(header));
  if (header[1] == 0) return {};
  cv::Mat m(header[1], header[2], header[0]);
  in.read(reinterpret_cast<char*>(m.data), static_cast<std::streamsize>(m.total() * m.elemSize()));
  return m;
}

// The frame from the cache file when it exists (its truth: the pose only), else simulated (and
// cached when a path is given).
cairn::synthetic::SimulatedFrame CachedFrame(
    const std::string& path, const std::function<cairn::synthetic::SimulatedFrame()>& simulate,
    const cairn::PinholeCamera& camera) {
  if (!path.empty()) {
    std::ifstream in(path, std::ios::binary);
    if (in) {
      cairn::synthetic::SimulatedFrame cached;
      cairn::Frame& f = cached.frame;
      double pose[8];
      in.read(reinterpret_cast<char*>(pose), sizeof(pose));
      f.timestamp = pose[0];
      cached.truth.T_world_camera =
          cairn::Pose3(Eigen::Quaterniond(pose[7], pose[4], pose[5], pose[6]),
                       Eigen::Vector3d(pose[1], pose[2], pose[3]));
      f.image = ReadMat(in);
      f.depth = ReadMat(in);
      f.valid = ReadMat(in);
      f.camera = camera;
      if (in) return cached;
    }
  }
  cairn::synthetic::SimulatedFrame simulated = simulate();
  const cairn::Frame& f = simulated.frame;
  if (!path.empty()) {
    std::ofstream out(path, std::ios::binary);
    const cairn::Pose3& T = *simulated.truth.T_world_camera;
    const double pose[8] = {f.timestamp,    T.translation.x(), T.translation.y(), T.translation.z(),
                            T.rotation.x(), T.rotation.y(),    T.rotation.z(),    T.rotation.w()};
    out.write(reinterpret_cast<const char*>(pose), sizeof(pose));
    WriteMat(out, f.image);
    WriteMat(out, f.depth);
    WriteMat(out, f.valid);
  }
  return simulated;
}

// Error of the estimated T_keyframe_frame against the true one, in the keyframe's camera frame.
nlohmann::json RelativeError(const cairn::Pose3& T_kf_est, const cairn::Pose3& T_kf_true) {
  const cairn::Pose3 E = T_kf_true.inverse() * T_kf_est;
  const Eigen::AngleAxisd aa(E.rotation);
  const Eigen::Vector3d w = aa.axis() * aa.angle() * 180.0 / M_PI;
  const Eigen::Vector3d dt = (T_kf_est.translation - T_kf_true.translation) * 1e3;
  return {{"dt_mm", {dt.x(), dt.y(), dt.z()}},
          {"t_mm", dt.norm()},
          {"dr_deg", {w.x(), w.y(), w.z()}},
          {"r_deg", aa.angle() * 180.0 / M_PI},
          {"motion_mm", T_kf_true.translation.norm() * 1e3},
          {"motion_deg", T_kf_true.angle() * 180.0 / M_PI}};
}

void RunSynthetic(std::size_t frames, const std::string& only_trajectory,
                  const std::string& only_sensor, double detection_scale, int icp_source_points,
                  const std::string& per_frame_path, const std::string& cache_dir) {
  std::ofstream per_frame;
  if (!per_frame_path.empty()) per_frame.open(per_frame_path);
  using namespace cairn::synthetic;
  const Scene scene = GenerateRubbleScene(SceneOptions{});
  for (const char* trajectory_name : {"traverse", "loop"}) {
    if (!only_trajectory.empty() && only_trajectory != trajectory_name) continue;
    for (SensorModel model : {SensorModel::kKinect, SensorModel::kStructuredLight}) {
      if (!only_sensor.empty() && only_sensor != ToString(model)) continue;
      const SyntheticSource source = RubbleBenchSequence(scene, trajectory_name, frames, model);
      const cairn::Trajectory& truth = source.trajectory();
      cairn::OdometryOptions options = cairn::OdometryOptions::ForMode(
          g_synthetic_mode.empty() ? cairn::OdometryMode::kSift
                                   : *cairn::OdometryModeFromString(g_synthetic_mode));
      if (detection_scale > 0) options.features.detection_scale = detection_scale;
      if (icp_source_points >= 0) options.icp.max_source_points = icp_source_points;
      ApplyOverrides(&options);
      cairn::VisualOdometry odometry(options);
      cairn::evaluation::RecallObserver recall(options);
      odometry.AddObserver(&recall);
      // The covisibility graph kept optimised, as `cairn odometry` runs it; the poses as given out
      // frame by frame (no final solve, no loop closure).
      cairn::LocalMapper mapper(odometry);
      double max_error = 0, odometry_ms = 0;
      int fallbacks = 0;
      cairn::evaluation::RecallCounts cluster_recall, keypoint_recall, appearance_recall;
      cairn::OdometryStageTimes stages;
      cairn::Pose3 T_world_camera;
      double clusters = 0;
      std::vector<cairn::Pose3> estimates;  // per frame, for the per-frame errors
      for (std::size_t i = 0; i < truth.size(); ++i) {
        std::string cache_path;
        if (!cache_dir.empty()) {
          const std::string folder = cache_dir + "/" + trajectory_name + "_" + ToString(model) +
                                     "_" + std::to_string(truth.size());
          std::filesystem::create_directories(folder);
          cache_path = folder + "/" + std::to_string(i) + ".bin";
        }
        const SimulatedFrame simulated = CachedFrame(
            cache_path, [&] { return source.FrameAt(i); }, source.Camera());
        const cairn::Frame& frame = simulated.frame;
        recall.Expect(simulated.truth);
        const cairn::OdometryFrameResult r = mapper.Process(frame);
        const cairn::evaluation::FrameRecall& frame_recall = recall.Last();
        odometry_ms += r.times.total;
        stages += r.times;
        fallbacks += r.fallback_reason.empty() ? 0 : 1;
        clusters += r.clusters;
        if (frame_recall.cluster) cluster_recall += *frame_recall.cluster;
        // The appearance-only pass (the seed's matching), before the guided pass replaced it.
        appearance_recall += frame_recall.appearance_cluster.value_or(
            frame_recall.cluster.value_or(cairn::evaluation::RecallCounts{}));
        if (frame_recall.keypoint) keypoint_recall += *frame_recall.keypoint;
        const cairn::Pose3 T_first_i = truth.front().T_world_body.inverse() * truth[i].T_world_body;
        max_error =
            std::max(max_error, (r.T_world_camera.translation - T_first_i.translation).norm());
        estimates.push_back(r.T_world_camera);
        if (per_frame.is_open()) {
          // The keyframe this frame was registered to (for a new keyframe: its predecessor).
          const auto& kfs = odometry.Keyframes();
          std::size_t kf_frame = 0;
          int kf_id = r.is_keyframe && kfs.size() >= 2 ? kfs[kfs.size() - 2].id : r.keyframe_id;
          for (std::size_t j = 0; j <= i; ++j)
            if (std::abs(truth[j].timestamp - kfs[static_cast<std::size_t>(kf_id)].timestamp) <
                1e-9)
              kf_frame = j;
          const cairn::Pose3 T_kf_est = estimates[kf_frame].inverse() * r.T_world_camera;
          const cairn::Pose3 T_kf_true =
              truth[kf_frame].T_world_body.inverse() * truth[i].T_world_body;
          nlohmann::json line = RelativeError(T_kf_est, T_kf_true);
          line["sequence"] = std::string(trajectory_name) + " " + ToString(model);
          line["frame"] = i;
          line["keyframe_frame"] = kf_frame;
          line["is_keyframe"] = r.is_keyframe;
          line["registration"] = cairn::ToString(r.registration);
          line["inliers"] = r.inliers;
          line["matches"] = r.keypoint_matches;
          line["degenerate"] = r.degenerate;
          line["dsig"] = r.used_dsig;
          line["error_mm"] = (r.T_world_camera.translation - T_first_i.translation).norm() * 1e3;
          per_frame << line.dump() << "\n";
        }
        T_world_camera = r.T_world_camera;
        std::cerr << "\r" << trajectory_name << " " << ToString(model) << " " << i + 1 << "/"
                  << truth.size() << std::flush;
      }
      std::cerr << "\n";
      const cairn::Pose3 T_first_last =
          truth.front().T_world_body.inverse() * truth.back().T_world_body;
      const double final_error = (T_world_camera.translation - T_first_last.translation).norm();
      const double length = PathLength(truth);
      std::cout << nlohmann::json{{"synthetic", trajectory_name},
                                  {"sensor", ToString(model)},
                                  {"frames", truth.size()},
                                  {"path_m", length},
                                  {"final_error_m", final_error},
                                  {"max_error_m", max_error},
                                  {"final_error_percent", 100.0 * final_error / length},
                                  {"max_error_percent", 100.0 * max_error / length},
                                  {"keyframes", odometry.Keyframes().size()},
                                  {"fallbacks", fallbacks},
                                  {"clusters_per_frame", clusters / truth.size()},
                                  {"cluster_recall", cluster_recall.Recall()},
                                  {"cluster_precision", cluster_recall.Precision()},
                                  {"appearance_cluster_recall", appearance_recall.Recall()},
                                  {"keypoint_recall", keypoint_recall.Recall()},
                                  {"keypoint_precision", keypoint_recall.Precision()},
                                  {"odometry_ms_per_frame", odometry_ms / truth.size()},
                                  {"stages_ms_per_frame",
                                   StagesJson(Scaled(stages, 1.0 / truth.size()))}}
                       .dump()
                << std::endl;
    }
  }
}

}  // namespace

// The real frames of one TUM folder: every method on the same frames, one JSON line each.
int RunReal(const std::string& folder, int repeats, const std::string& only, double detection_scale,
            int icp_source_points, const std::string& trajectories_dir) {
  if (!std::filesystem::exists(folder)) {
    std::cerr << "odometry_bench: " << folder
              << " not found (the shared datasets are absent); skipped\n";
    return 0;
  }
  try {
    cairn::TumRgbdSource source(folder);
    std::vector<cairn::Frame> frames;
    cairn::Trajectory truth;
    for (std::size_t i = 0; i < source.Size(); ++i) {
      cairn::FrameTruth frame_truth;
      frames.push_back(source.Load(i, &frame_truth));
      if (frame_truth.T_world_camera)
        truth.push_back({frames.back().timestamp, *frame_truth.T_world_camera});
    }
    const cairn::PinholeCamera& c = source.Camera();
    const cv::Mat K = (cv::Mat_<float>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);

    struct Method {
      std::string name;
      std::function<RunResult()> run;
    };
    const std::vector<Method> methods = {
        {"cairn sift",
         [&] {
           return RunCairn(frames, cairn::OdometryMode::kSift, detection_scale, icp_source_points,
                           false);
         }},
        {"cairn orb",
         [&] {
           return RunCairn(frames, cairn::OdometryMode::kOrb, detection_scale, icp_source_points,
                           false);
         }},
        {"cairn sift chain",
         [&] {
           return RunCairn(frames, cairn::OdometryMode::kSift, detection_scale, icp_source_points,
                           true);
         }},
        {"cairn orb chain",
         [&] {
           return RunCairn(frames, cairn::OdometryMode::kOrb, detection_scale, icp_source_points,
                           true);
         }},
        {"opencv RgbdOdometry",
         [&] { return RunOpenCv(frames, cv::rgbd::RgbdOdometry::create(K)); }},
        {"opencv ICPOdometry", [&] { return RunOpenCv(frames, cv::rgbd::ICPOdometry::create(K)); }},
        {"opencv RgbdICPOdometry",
         [&] { return RunOpenCv(frames, cv::rgbd::RgbdICPOdometry::create(K)); }},
    };
    for (const Method& m : methods) {
      if (!only.empty() && m.name.find(only) == std::string::npos) continue;
      std::vector<RunResult> runs;
      for (int k = 0; k < repeats; ++k) runs.push_back(m.run());
      std::vector<double> cpu;
      for (const RunResult& r : runs) cpu.push_back(r.cpu_ms_per_frame);
      std::sort(cpu.begin(), cpu.end());
      std::sort(runs.begin(), runs.end(), [](const RunResult& x, const RunResult& y) {
        return x.ms_per_frame < y.ms_per_frame;
      });
      const RunResult& median = runs[runs.size() / 2];
      const cairn::evaluation::RpeResult rpe =
          cairn::evaluation::ComputeRpe(truth, median.trajectory);
      nlohmann::json line{
          {"method", m.name},
          {"sequence", std::filesystem::path(folder).filename().string()},
          {"frames", frames.size()},
          {"ate_rmse_m", cairn::evaluation::ComputeAte(truth, median.trajectory).error.rmse},
          {"rpe_1s_translation_rmse_m", rpe.translation.rmse},
          {"rpe_1s_rotation_rmse_deg", rpe.rotation_deg.rmse},
          {"ms_per_frame_median", median.ms_per_frame},
          {"cpu_ms_per_frame_median", cpu[cpu.size() / 2]},
          {"repeats", repeats}};
      if (median.stages) line["stages_ms_per_frame"] = StagesJson(*median.stages);
      if (median.keyframes >= 0) line["keyframes"] = median.keyframes;
      if (!trajectories_dir.empty()) {
        std::string file =
            std::filesystem::path(folder).filename().string() + "_" + m.name + ".txt";
        std::replace(file.begin(), file.end(), ' ', '_');
        std::filesystem::create_directories(trajectories_dir);
        const std::string path = (std::filesystem::path(trajectories_dir) / file).string();
        cairn::WriteTumTrajectory(path, median.trajectory);
        line["trajectory_file"] = path;
      }
      std::cout << line.dump() << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "odometry_bench: " << folder << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

int main(int argc, char** argv) {
  const std::string folder = std::string(CAIRN_SHARED_DATASETS_DIR) + "/rgbd/tum_fr1_xyz_first37";
  std::vector<std::string> folders;  // the TUM folders given (default: the shared fr1/xyz)
  int repeats = 3;
  std::size_t synthetic_frames = 0;
  bool real = true;
  double detection_scale =
      0;  // > 0: OdometryOptions::features.detection_scale of the cairn methods
  int icp_source_points = -1;  // >= 0: OdometryOptions::icp.max_source_points (0 = all)
  std::string only;            // run only the real-frame methods whose name contains this
  std::string only_trajectory, only_sensor;  // synthetic: "traverse" | "loop", a sensor model name
  std::string per_frame_path;                // synthetic: per-frame errors (JSON lines)
  std::string trajectories_dir;              // real: each method's trajectory (TUM files)
  std::string cache_dir;                     // synthetic: rendered frames kept here
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else if (a == "--synthetic" && i + 1 < argc)
      synthetic_frames = static_cast<std::size_t>(std::atol(argv[++i]));
    else if (a == "--no-real")
      real = false;
    else if (a == "--only" && i + 1 < argc)
      only = argv[++i];
    else if (a == "--detection-scale" && i + 1 < argc)
      detection_scale = std::atof(argv[++i]);
    else if (a == "--icp-source-points" && i + 1 < argc)
      icp_source_points = std::atoi(argv[++i]);
    else if (a == "--trajectory" && i + 1 < argc)
      only_trajectory = argv[++i];
    else if (a == "--sensor" && i + 1 < argc)
      only_sensor = argv[++i];
    else if (a == "--per-frame" && i + 1 < argc)
      per_frame_path = argv[++i];
    else if (a == "--cache" && i + 1 < argc)
      cache_dir = argv[++i];
    else if (a == "--trajectories" && i + 1 < argc)
      trajectories_dir = argv[++i];
    else if (a == "--icp-huber" && i + 1 < argc)
      g_icp_huber = std::atof(argv[++i]);
    else if (a == "--icp-boundary" && i + 1 < argc)
      g_icp_boundary = std::atof(argv[++i]);
    else if (a == "--keyframe-min-matches" && i + 1 < argc)
      g_keyframe_min_matches = std::atoi(argv[++i]);
    else if (a == "--flann-checks" && i + 1 < argc)
      g_flann_checks = std::atoi(argv[++i]);
    else if (a == "--synthetic-mode" && i + 1 < argc) {
      g_synthetic_mode = argv[++i];
      if (!cairn::OdometryModeFromString(g_synthetic_mode)) {
        std::fprintf(stderr, "--synthetic-mode: '%s' is not a mode (sift, orb or dsig)\n",
                     g_synthetic_mode.c_str());
        return 2;
      }
    } else if (a == "--icp-tolerance" && i + 1 < argc)
      g_icp_tolerance = std::atof(argv[++i]);
    else if (a == "--icp-max-iterations" && i + 1 < argc)
      g_icp_max_iterations = std::atoi(argv[++i]);
    else if (a == "--min-cluster-keypoints" && i + 1 < argc)
      g_min_cluster_keypoints = std::atoi(argv[++i]);
    else if (a == "--priority-features" && i + 1 < argc)
      g_priority_features = std::atoi(argv[++i]);
    else if (a == "--priority-candidates" && i + 1 < argc)
      g_priority_candidates = std::atoi(argv[++i]);
    else if (a == "--max-features" && i + 1 < argc)
      g_max_features = std::atoi(argv[++i]);
    else if (a == "--regions-need-members" && i + 1 < argc)
      g_regions_need_members = std::atoi(argv[++i]);
    else if (a == "--icp-depth-weighting" && i + 1 < argc)
      g_depth_weighting = std::atoi(argv[++i]);
    else
      folders.push_back(a);
  }
  if (folders.empty()) folders.push_back(folder);
  if (synthetic_frames > 0) {
    try {
      RunSynthetic(synthetic_frames, only_trajectory, only_sensor, detection_scale,
                   icp_source_points, per_frame_path, cache_dir);
    } catch (const std::exception& e) {
      std::cerr << "odometry_bench: synthetic: " << e.what() << "\n";
      return 1;
    }
  }
  if (!real) return 0;
  for (const std::string& sequence : folders)
    if (const int code =
            RunReal(sequence, repeats, only, detection_scale, icp_source_points, trajectories_dir))
      return code;
  return 0;
}
