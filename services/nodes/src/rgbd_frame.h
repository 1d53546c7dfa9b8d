#pragma once
// rt/cairn/rgbd samples (dds/records.h RgbdFrameRecord, already validated by FromIdl) as frontend
// frames.

#include "cairn/dds/records.h"
#include "cairn/frontend/frame.h"

namespace cairn::nodes {

// Colour becomes BGR CV_8UC3 (rgb8, bgr8) or CV_8UC1 (mono8); depth becomes CV_32FC1 metres
// (16UC1: value / depth_scale; 32FC1: value / depth_scale, 0 or NaN = no data); the camera has the
// record's size and intrinsics and no distortion. Throws InputError for a record FromIdl would
// reject (unknown encodings, sizes that do not match).
Frame FrameFromRecord(const dds::RgbdFrameRecord& record);

}  // namespace cairn::nodes
