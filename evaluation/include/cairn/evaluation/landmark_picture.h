#pragma once
// The picture of `cairn landmarks` (like seed 000 Figs. 8-9): a frame's keypoints and landmark
// clusters on the left, its reference keyframe on the right, and the cluster matches
// between them (green: agree with the registration, red: not), with a caption.

#include <cstddef>
#include <string>

#include <opencv2/core.hpp>

#include "cairn/frontend/frame.h"
#include "cairn/frontend/frame_detail_observer.h"
#include "cairn/frontend/visual_odometry.h"

namespace cairn::evaluation {

// A frame's reference keyframe and the frame that keyframe holds.
struct ReferenceView {
  const Frame* frame = nullptr;                // the keyframe's image
  const OdometryKeyframe* keyframe = nullptr;  // its features and clusters
  std::size_t frame_index = 0;                 // its 0-based index in the sequence
};

struct LandmarkPicture {
  cv::Mat image;        // CV_8UC3, twice the frame's width
  std::string caption;  // also drawn on the image's top line
};

// Draws frame `frame_index` (`frame`, with what the odometry extracted from it in `detail`);
// `reference` empty (no frame): the first keyframe, nothing to match.
LandmarkPicture DrawLandmarkPicture(const Frame& frame, std::size_t frame_index,
                                    const OdometryFrameDetail& detail,
                                    const ReferenceView& reference);

}  // namespace cairn::evaluation
