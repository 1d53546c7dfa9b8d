#pragma once
// One sensor frame as the frontend sees it, from any source (dataset, simulation, live sensor).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cairn/frontend/camera.h"
#include "cairn/frontend/frame_truth.h"

namespace cairn {

struct Frame {
  double timestamp = 0.0;  // seconds
  // Colour image CV_8UC3 (BGR, OpenCV's order) or grey intensity CV_8UC1.
  cv::Mat image;
  // Depth along the optical axis, CV_32FC1, metres; 0 or NaN = no data. Registered to `image`.
  cv::Mat depth;
  // Per-pixel validity/quality mask CV_8UC1 (255 = the depth is trusted). Empty = every pixel with
  // finite positive depth is valid.
  cv::Mat valid;
  // The depth image's capture time minus `timestamp` (the image's capture), seconds; negative:
  // the depth was captured first. 0 for sensors that capture both at once.
  double depth_time_offset_s = 0.0;
  PinholeCamera camera;

  // Optional: time-of-flight amplitude CV_32FC1 (sensor units).
  cv::Mat amplitude;
  // Optional: the phase-shifted fringe images the depth came from (CV_8UC1 or CV_32FC1), in groups
  // of three (seed 000 Eqs. 1-3: shifts -2pi/3, 0, +2pi/3), one group per fringe frequency.
  std::vector<cv::Mat> fringe;

  // Where the frame came from, for messages ("rgbd_dataset/rgb/1305031102.175304.png").
  std::string source;

  // The validity mask actually in force: `valid` if set, else finite positive depth.
  cv::Mat ValidMask() const;
};

// A sequence of frames. Next() returns std::nullopt at the end; bad data throws InputError naming
// the file and what is wrong. Ground truth, where the source has it, comes beside the frame from
// LastTruth(), never inside it.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::optional<Frame> Next() = 0;
  // The truth of the frame the last Next() returned; null when the source has none for it (or
  // Next() has not been called). Valid until the next call of Next().
  virtual const FrameTruth* LastTruth() const { return nullptr; }
  // Number of frames if known in advance (0 if not).
  virtual std::size_t Size() const { return 0; }
  virtual const PinholeCamera& Camera() const = 0;
};

}  // namespace cairn
