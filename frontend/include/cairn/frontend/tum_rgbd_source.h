#pragma once
// Frames from a folder in the TUM RGB-D layout:
//
//   rgb.txt, depth.txt        "timestamp filename" lines ('#' comments; ',' and tabs separate like
//                             spaces), timestamps in seconds, strictly increasing
//   associations.txt          optional: "rgb_stamp rgb_file depth_stamp depth_file" lines
//   groundtruth.txt           optional: TUM trajectory, T_world_camera (colour optical frame)
//   camera.json               optional: intrinsics + depth scale + sensor (camera_io.h)
//   rgb/*.png                 colour, 8-bit; depth/*.png: 16-bit, depth_scale units per metre
//   depth_gt/<stem>.tiff      optional (synthetic): noise-free depth, CV_32F, metres
//   ids/<stem>.tiff, faces/<stem>.tiff   optional (synthetic): object / face ids, integer
//   amplitude/<stem>.tiff     optional (ToF): amplitude, CV_32F
// where <stem> is the depth file's name without extension.
//
// Pairs: associations.txt if present (and options.use_associations_file), otherwise TUM's
// associate.py rule on rgb.txt / depth.txt (AssociateByTimestamp: all pairs with
// |t_rgb - t_depth| < max_difference, greedy by increasing |dt|, one-to-one, sorted by time).
// Frame::timestamp is the colour stamp, and the truth's pose (LastTruth, Load) is the
// groundtruth.txt pose nearest to it (not interpolated, not at the depth stamp: fr1 depth lags
// colour by up to 17 ms, i.e. a few mm of camera motion). All bad data throws InputError /
// ParseError naming the file.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "cairn/frontend/camera_io.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/frame_truth.h"
#include "cairn/graph/trajectory.h"

namespace cairn {

struct TumRgbdOptions {
  // "" = automatic: <folder>/camera.json if present; else fr1/fr2/fr3 guessed from "freiburgN"
  // (or an "frN" token) in the folder name or in rgb.txt's "# file: '...'" header; else
  // ros-default. Otherwise a preset name "fr1", "fr2", "fr3", "ros-default", or a camera.json path.
  std::string intrinsics;
  // Raw depth units per metre. <= 0: the camera file's depth_scale if one is used or the folder
  // has camera.json, else 5000 (TUM).
  double depth_scale = 0.0;
  double max_difference = 0.02;       // s, rgb-depth association window
  bool use_associations_file = true;  // false: ignore associations.txt, associate the lists
  bool attach_ground_truth = true;    // nearest groundtruth.txt pose -> FrameTruth::T_world_camera
  double ground_truth_max_difference = 0.02;  // s
  // depth_gt/, ids/, faces/ (into FrameTruth) and amplitude/ (into Frame) when present.
  bool load_synthetic_extras = true;
};

struct TumRgbdEntry {
  double rgb_timestamp = 0.0;
  std::string rgb_file;  // as listed (relative to the folder)
  double depth_timestamp = 0.0;
  std::string depth_file;
  std::optional<Pose3> T_world_camera_truth;
};

// Reads a TUM "timestamp filename" list: (stamp, file) per entry. ParseError (file:line) for a
// malformed line or a timestamp not greater than the previous one; InputError if the file cannot
// be opened or has no entries.
std::vector<std::pair<double, std::string>> ReadTumFileList(const std::string& path);

class TumRgbdSource : public FrameSource {
 public:
  // Reads the lists, associates, chooses the camera; throws InputError on bad lists / calibration.
  // Images are read lazily (Next / Load).
  explicit TumRgbdSource(const std::string& folder, const TumRgbdOptions& options = {});

  std::optional<Frame> Next() override;
  const FrameTruth* LastTruth() const override { return last_truth_ ? &*last_truth_ : nullptr; }
  std::size_t Size() const override { return entries_.size(); }
  const PinholeCamera& Camera() const override { return camera_; }

  // Loads pair `index` (< Size()) regardless of the read position; `truth` (optional) receives
  // what the folder knows of it (the pose and the synthetic extras; empty fields where it has
  // none).
  Frame Load(std::size_t index, FrameTruth* truth = nullptr) const;
  void Rewind() { next_ = 0; }

  const std::vector<TumRgbdEntry>& Entries() const { return entries_; }
  // Which calibration was chosen and why, e.g. "fr1 (guessed from 'freiburg1' in rgb.txt)",
  // "camera.json (/data/seq/camera.json)", "ros-default (default)".
  const std::string& IntrinsicsSource() const { return intrinsics_source_; }
  double DepthScale() const { return depth_scale_; }
  // The "sensor" block of the camera file, if one was read (model "none" otherwise).
  const SensorDescription& Sensor() const { return sensor_; }
  // true if the pairs came from associations.txt.
  bool UsedAssociationsFile() const { return used_associations_file_; }
  bool HasGroundTruth() const { return has_ground_truth_; }
  const std::string& Folder() const { return folder_; }

 private:
  std::string folder_;
  TumRgbdOptions options_;
  PinholeCamera camera_;
  SensorDescription sensor_;
  std::string intrinsics_source_;
  double depth_scale_ = 5000.0;
  std::vector<TumRgbdEntry> entries_;
  bool used_associations_file_ = false;
  bool has_ground_truth_ = false;
  std::optional<FrameTruth> last_truth_;  // of the frame Next() returned last, if it has any
  std::size_t next_ = 0;
};

}  // namespace cairn
