#include "cairn/evaluation/decoded_sequence.h"

#include <chrono>
#include <filesystem>
#include <optional>

#include "cairn/frontend/tum_rgbd_writer.h"
#include "cairn/graph/error.h"

namespace cairn::evaluation {

namespace fs = std::filesystem;

nlohmann::ordered_json DecodedSequence::Json() const {
  nlohmann::ordered_json stats;
  stats["frames"] = frames;
  stats["frames_with_ground_truth"] = frames_with_ground_truth;
  stats["frames_per_second"] = FramesPerSecond();
  if (frames_with_ground_truth > 0) depth_error.AppendJson(stats);
  return stats;
}

DecodedSequence DecodeSequence(const DecodeSequenceOptions& options) {
  FringeSequenceSource source(options.input, options.decode);
  const ProjectorCalibration& calibration = source.Calibration();
  TumRgbdWriterOptions layout;
  layout.rgb_header =
      "# colour images (structured-light texture I', 8-bit grey)\n# decoded by cairn decode\n";
  layout.depth_header =
      "# depth maps (16-bit PNG, 5000 per metre, 0 = invalid)\n# decoded by cairn decode\n";
  TumRgbdWriter writer(options.output, layout);

  DecodedSequence result;
  const std::size_t total = source.Size();
  while (true) {
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<Frame> frame = source.Next();
    result.decode_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!frame) break;
    const FringeFrameEntry& entry = source.Entries()[result.frames];
    ++result.frames;
    writer.Add(entry.stamp, frame->image, frame->depth, frame->valid);
    const FrameTruth* truth = source.LastTruth();
    if (truth != nullptr && !truth->depth.empty()) {
      ++result.frames_with_ground_truth;
      bool from_generator = false;
      const cv::Mat visible =
          BothVisibleMask(options.input, entry.stamp, truth->depth, calibration, &from_generator);
      result.depth_error.AddFrame(frame->depth, frame->valid, truth->depth, visible,
                                  from_generator);
    }
    if (total && options.progress) options.progress(result.frames, total);
  }
  writer.Close();
  const fs::path in(options.input), out(options.output);
  if (fs::weakly_canonical(in) != fs::weakly_canonical(out)) {
    for (const char* name : {"groundtruth.txt", "camera.json"}) {
      if (!fs::exists(in / name)) continue;
      std::error_code ec;
      fs::copy_file(in / name, out / name, fs::copy_options::overwrite_existing, ec);
      if (ec) throw InputError((out / name).string() + ": cannot copy (" + ec.message() + ")");
    }
  }
  return result;
}

}  // namespace cairn::evaluation
