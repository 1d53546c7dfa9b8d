// Synthetic sequences on the fly and on disk (synthetic/sequence.h).

#include "cairn/datasets/synthetic/sequence.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cairn/datasets/synthetic/image_files.h"
#include "cairn/frontend/camera_io.h"
#include "cairn/frontend/tum_rgbd_writer.h"
#include "cairn/graph/checked_output_file.h"
#include "cairn/graph/error.h"

namespace cairn::synthetic {
namespace {

namespace fs = std::filesystem;

}  // namespace

PinholeCamera SyntheticCamera(int width, int height, SensorModel model) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw InputError("camera: width and height must be in [1, 16384] (got " +
                     std::to_string(width) + "x" + std::to_string(height) + ")");
  PinholeCamera c;
  if (model == SensorModel::kStructuredLight) {
    c = DefaultStructuredLightRig().camera;
    const double sx = static_cast<double>(width) / c.width,
                 sy = static_cast<double>(height) / c.height;
    c.fx *= sx;
    c.fy *= sy;
    c.cx = (c.cx + 0.5) * sx - 0.5;
    c.cy = (c.cy + 0.5) * sy - 0.5;
  } else {
    c.fx = c.fy = 525.0 * width / 640.0;
    c.cx = (width - 1) / 2.0;
    c.cy = (height - 1) / 2.0;
  }
  c.width = width;
  c.height = height;
  return c;
}

std::string StampName(double timestamp) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6f", timestamp);
  return buffer;
}

Scene SceneForFrame(const Scene& scene, const SequenceOptions& options, std::size_t index) {
  if (!options.relight || index < options.relight->from_frame) return scene;
  const Relighting& r = *options.relight;
  if (!(r.light_direction_world.norm() > 1e-9) || !r.light_direction_world.allFinite())
    throw InputError("relighting: the light direction must be finite and not zero");
  if (!(r.ambient >= 0.0 && r.ambient <= 1.0))
    throw InputError("relighting: ambient must be in [0, 1]");
  Scene relit = scene;
  relit.light_direction_world = r.light_direction_world;
  relit.ambient = r.ambient;
  return relit;
}

SequenceStats WriteSequence(const std::string& dir, const Scene& scene,
                            const Trajectory& trajectory, const SequenceOptions& options) {
  if (trajectory.empty()) throw InputError("synth: the trajectory has no poses");
  std::string error;
  if (!options.camera.IsValid(&error)) throw InputError("synth: camera: " + error);
  const SensorModel model = options.sensor.model;
  const bool tof = model == SensorModel::kTof, sl = model == SensorModel::kStructuredLight;
  std::vector<std::string> subdirs{"rgb", "depth", "depth_gt", "ids", "faces"};
  if (tof) subdirs.push_back("amplitude");
  if (sl) {
    subdirs.push_back("fringe");
    subdirs.push_back("projector_visible");
  }
  try {
    for (const auto& s : subdirs) fs::create_directories(fs::path(dir) / s);
  } catch (const fs::filesystem_error& e) {
    throw InputError(dir + ": cannot create the output folder: " + e.what());
  }
  const std::string root = (fs::path(dir) / "").string();

  // Metadata first: a failure shows before any rendering.
  WriteSceneJson(root + "scene.json", scene);
  WriteCameraJson(root + "camera.json", options.camera, options.sensor.Describe());
  if (sl) {
    std::ifstream in(root + "camera.json");
    nlohmann::json j = nlohmann::json::parse(in);
    ProjectorCalibration rig = options.sensor.rig;
    rig.camera = options.camera;
    j["projector"] = nlohmann::json::parse(ProjectorCalibrationToJson(rig));
    CheckedOutputFile out(root + "camera.json");
    out.stream() << j.dump(2) << "\n";
    out.Close();
  }
  Trajectory truth;
  truth.reserve(trajectory.size());

  TumRgbdWriterOptions layout;
  layout.rgb_header = "# color images\n# synthetic rubble scene (cairn synth)\n";
  layout.depth_header =
      "# depth maps\n# synthetic rubble scene (cairn synth), 5000 units per metre\n";
  layout.write_rgb = [](const std::string& path, const cv::Mat& image) {
    WritePng(path, image, PngFilter::kAverage);
  };
  layout.write_depth = [](const std::string& path, const cv::Mat& image) {
    WritePng(path, image, PngFilter::kSub);
  };
  TumRgbdWriter tum(dir, layout);
  std::unique_ptr<CheckedOutputFile> fringe_txt;
  if (sl) {
    fringe_txt = std::make_unique<CheckedOutputFile>(root + "fringe.txt");
    fringe_txt->stream()
        << "# fringe images per frame: timestamp I1 I2 I3 per period (coarse to fine)\n";
  }
  // Images go through image_files.h (5-10x faster than cv::imwrite), each with the PNG filter that
  // suits it best among the cheap ones (measured on the rubble frames): colour, average; depth,
  // sub; fringes and masks, up (the fringes vary along the rows, much less down the columns).
  SequenceStats stats;
  using Clock = std::chrono::steady_clock;
  std::optional<Scene> relit;  // the relit scene, made once
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const auto t0 = Clock::now();
    cv::Mat visible;
    if (!relit && options.relight && i >= options.relight->from_frame)
      relit = SceneForFrame(scene, options, i);
    const SimulatedFrame simulated = SimulateFrame(
        relit ? *relit : scene, options.camera, trajectory[i].T_world_body, trajectory[i].timestamp,
        options.sensor, MixSeed(options.noise_seed, i), sl ? &visible : nullptr);
    const Frame& frame = simulated.frame;
    const auto t1 = Clock::now();
    const std::string stamp = StampName(trajectory[i].timestamp);
    tum.Add(stamp, frame.image, frame.depth);
    WriteTiff(root + "depth_gt/" + stamp + ".tiff", simulated.truth.depth);
    WriteTiff(root + "ids/" + stamp + ".tiff", simulated.truth.object_ids);
    WriteTiff(root + "faces/" + stamp + ".tiff", simulated.truth.face_ids);
    if (tof) WriteTiff(root + "amplitude/" + stamp + ".tiff", frame.amplitude);
    if (sl) {
      fringe_txt->stream() << stamp;
      for (std::size_t k = 0; k < frame.fringe.size(); ++k) {
        const std::string name = "fringe/" + stamp + "_" + std::to_string(k) + ".png";
        cv::Mat image = frame.fringe[k];
        if (image.type() != CV_8UC1) image.convertTo(image, CV_8UC1);
        WritePng(root + name, image, PngFilter::kUp);
        fringe_txt->stream() << " " << name;
      }
      fringe_txt->stream() << "\n";
      if (!visible.empty())
        WritePng(root + "projector_visible/" + stamp + ".png", visible, PngFilter::kUp,
                 PngContent::kFlat);
    }
    truth.push_back({trajectory[i].timestamp, trajectory[i].T_world_body});
    const auto t2 = Clock::now();
    stats.render_seconds += std::chrono::duration<double>(t1 - t0).count();
    stats.write_seconds += std::chrono::duration<double>(t2 - t1).count();
    ++stats.frames;
    if (options.progress) options.progress(i + 1, trajectory.size());
  }
  tum.Close();
  if (fringe_txt) fringe_txt->Close();
  WriteTumTrajectory(root + "groundtruth.txt", truth);
  return stats;
}

SyntheticSource::SyntheticSource(Scene scene, Trajectory trajectory, SequenceOptions options)
    : scene_(std::move(scene)), trajectory_(std::move(trajectory)), options_(std::move(options)) {
  std::string error;
  if (!options_.camera.IsValid(&error)) throw InputError("SyntheticSource: camera: " + error);
}

SimulatedFrame SyntheticSource::FrameAt(std::size_t i) const {
  if (i >= trajectory_.size())
    throw InputError("SyntheticSource: frame " + std::to_string(i) + " out of range");
  SimulatedFrame f = SimulateFrame(SceneForFrame(scene_, options_, i), options_.camera,
                                   trajectory_[i].T_world_body, trajectory_[i].timestamp,
                                   options_.sensor, MixSeed(options_.noise_seed, i));
  f.frame.source = "synthetic/" + StampName(trajectory_[i].timestamp);
  return f;
}

std::optional<Frame> SyntheticSource::Next() {
  last_truth_.reset();
  if (next_ >= trajectory_.size()) return std::nullopt;
  SimulatedFrame f = FrameAt(next_++);
  last_truth_ = std::move(f.truth);
  return std::move(f.frame);
}

}  // namespace cairn::synthetic
