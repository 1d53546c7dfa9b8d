#pragma once
// Synthetic sequences: rendering a scene along a trajectory through a sensor model, on the fly
// (SyntheticSource) or to a TUM-layout folder (WriteSequence). Both produce the same frames: frame
// i uses the noise seed MixSeed(noise_seed, i), independent of the order frames are made in.
//
// Folder layout (<stamp> = the timestamp printed "%.6f"):
//   rgb/<stamp>.png          8-bit BGR colour (with colour noise)
//   depth/<stamp>.png        16-bit depth, 5000 units per metre, 0 = no data (the sensor model's)
//   depth_gt/<stamp>.tiff    CV_32FC1 noise-free depth, metres (0 = nothing)
//   ids/<stamp>.tiff         CV_32SC1 object ids (0 = nothing)
//   faces/<stamp>.tiff       CV_32SC1 face ids (object_id * 16 + face)
//   amplitude/<stamp>.tiff   CV_32FC1 ToF amplitude (tof only)
//   fringe/<stamp>_<k>.png   8-bit fringe images, k = 0 .. 3G-1 (structured-light only), listed in
//                            fringe.txt; projector_visible/<stamp>.png: 255 where the pixel is seen
//                            by the camera and lit by the projector
//   rgb.txt, depth.txt, associations.txt, groundtruth.txt (TUM formats; T_world_camera)
//   scene.json, camera.json (camera_io.h; structured light adds the "projector" block)
// The images are written by image_files.h: standard PNG, and TIFF with lossless deflate
// compression and a predictor (any TIFF reader, cv::imread included, reads them; the pixel types
// are the ones listed above).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/simulated_frame.h"
#include "cairn/frontend/frame.h"
#include "cairn/graph/trajectory.h"

namespace cairn::synthetic {

// The synthetic camera: fx = fy = 525 * width / 640, centred principal point ((w-1)/2, (h-1)/2);
// for structured light the rig's camera (DefaultStructuredLightRig) scaled to width x height.
PinholeCamera SyntheticCamera(int width, int height, SensorModel model);

/// A change of lighting part-way through a sequence (a revisit at another time of day): from frame
/// `from_frame` on, the scene's light and ambient are replaced.
struct Relighting {
  std::size_t from_frame = 0;
  Eigen::Vector3d light_direction_world{0.3, -0.5, -0.8};  // direction the light travels, != 0
  double ambient = 0.35;                                   // in [0, 1]
};

struct SequenceOptions {
  PinholeCamera camera;  // SyntheticCamera(640, 480, ...) by default
  SensorConfig sensor;
  std::uint64_t noise_seed = 1;
  std::optional<Relighting> relight;  // scene.json holds the lighting of the first frames
  // Called after every frame written (done, total); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

// The scene as frame `index` sees it: `scene`, relit when options.relight says so. Throws
// InputError for a zero light direction or an ambient outside [0, 1].
Scene SceneForFrame(const Scene& scene, const SequenceOptions& options, std::size_t index);

// "%.6f" of a timestamp, as used in the file names.
std::string StampName(double timestamp);

struct SequenceStats {
  std::size_t frames = 0;
  double render_seconds = 0.0;  // rendering + sensor model
  double write_seconds = 0.0;   // image encoding and file writes
};

// Writes the folder (created if missing; existing files are overwritten). Throws InputError if a
// file cannot be written or the trajectory is empty.
SequenceStats WriteSequence(const std::string& dir, const Scene& scene,
                            const Trajectory& trajectory, const SequenceOptions& options);

// Renders frames on the fly, exactly as WriteSequence writes them; LastTruth() has every frame's
// truth.
class SyntheticSource : public FrameSource {
 public:
  SyntheticSource(Scene scene, Trajectory trajectory, SequenceOptions options);
  std::optional<Frame> Next() override;
  const FrameTruth* LastTruth() const override { return last_truth_ ? &*last_truth_ : nullptr; }
  std::size_t Size() const override { return trajectory_.size(); }
  const PinholeCamera& Camera() const override { return options_.camera; }
  // Frame i and its truth (any order).
  SimulatedFrame FrameAt(std::size_t i) const;
  const Scene& scene() const { return scene_; }
  const Trajectory& trajectory() const { return trajectory_; }

 private:
  Scene scene_;
  Trajectory trajectory_;
  SequenceOptions options_;
  std::optional<FrameTruth> last_truth_;
  std::size_t next_ = 0;
};

}  // namespace cairn::synthetic
