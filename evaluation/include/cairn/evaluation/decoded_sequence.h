#pragma once
// A fringe sequence (the layout in frontend/structured_light.h) decoded into a TUM RGB-D folder
// (frontend/tum_rgbd_writer.h: rgb/ holds the texture I' as 8-bit grey, depth/ the decoded depth,
// 0 = invalid), with copies of groundtruth.txt and camera.json, and, where the sequence has
// depth_gt/, the depth error of the decoder (depth_error.h).

#include <cstddef>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "cairn/evaluation/depth_error.h"
#include "cairn/frontend/structured_light.h"

namespace cairn::evaluation {

struct DecodeSequenceOptions {
  std::string input;   // fringe sequence folder
  std::string output;  // TUM folder to write (created; may be the input folder)
  DecodeOptions decode;
  // Called after every frame (done, total); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct DecodedSequence {
  std::size_t frames = 0;
  std::size_t frames_with_ground_truth = 0;
  double decode_seconds = 0.0;      // reading and decoding the fringe images, writing excluded
  DepthErrorEvaluator depth_error;  // over the frames with ground truth

  double FramesPerSecond() const { return decode_seconds > 0.0 ? frames / decode_seconds : 0.0; }
  // `cairn decode --stats-json`: frames, frames_with_ground_truth, frames_per_second, then, with
  // ground truth, the depth error entries (DepthErrorEvaluator::AppendJson).
  nlohmann::ordered_json Json() const;
};

// Decodes options.input into options.output. Throws InputError for unreadable input or a file
// that cannot be written (naming it).
DecodedSequence DecodeSequence(const DecodeSequenceOptions& options);

}  // namespace cairn::evaluation
