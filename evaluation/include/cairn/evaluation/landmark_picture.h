#pragma once
// The picture of `cairn landmarks` (like seed 000 Figs. 8-9): a caption bar on top; the frame's
// keypoints and landmark clusters in the left panel and its reference keyframe's in the right,
// each panel labelled; the cluster matches between them (green: agree with the registration, red:
// not), at most max_matches of them drawn (an even sample, the disagreeing ones first); a legend
// of the symbols at the bottom. On dense scenes the clustered keypoints become dots so that the
// landmark outlines stay legible.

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

struct LandmarkPictureOptions {
  std::size_t max_matches = 80;       // match lines drawn at most (the caption counts all)
  std::size_t dense_keypoints = 400;  // more clustered keypoints in a panel: drawn as dots
};

struct LandmarkPicture {
  cv::Mat image;        // CV_8UC3, twice the frame's width, a caption bar and a legend taller
  std::string caption;  // also drawn in the bar on top
  std::size_t matches = 0, matches_drawn = 0;
};

// Draws frame `frame_index` (`frame`, with what the odometry extracted from it in `detail`);
// `reference` empty (no frame): the first keyframe, nothing to match.
LandmarkPicture DrawLandmarkPicture(const Frame& frame, std::size_t frame_index,
                                    const OdometryFrameDetail& detail,
                                    const ReferenceView& reference,
                                    const LandmarkPictureOptions& options = {});

}  // namespace cairn::evaluation
