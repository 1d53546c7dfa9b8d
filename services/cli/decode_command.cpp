// cairn decode --in DIR --out DIR [--stats-json FILE]: decodes a fringe sequence (the layout in
// cairn/frontend/structured_light.h) into a TUM RGB-D folder: rgb/ (the texture I' as 8-bit grey),
// depth/ (16-bit PNG, 5000 per metre, 0 = invalid), rgb.txt, depth.txt, associations.txt, and
// copies of groundtruth.txt and camera.json (evaluation/decoded_sequence.h). With depth_gt/ present
// it prints and writes the depth error statistics (evaluation/depth_error.h).

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "cairn/evaluation/decoded_sequence.h"
#include "cairn/graph/error.h"
#include "cli/commands.h"
#include "cli/terminal.h"

namespace cairn::cli {
namespace {

void RunDecode(evaluation::DecodeSequenceOptions options, const std::string& stats_json) {
  options.progress = [](std::size_t done, std::size_t total) {
    ProgressLine("decode: frame " + std::to_string(done) + "/" + std::to_string(total));
  };
  const evaluation::DecodedSequence decoded = evaluation::DecodeSequence(options);
  EndProgress();
  std::printf("decode: %zu frames -> %s (%.1f frames/s including image reading)\n", decoded.frames,
              options.output.c_str(), decoded.FramesPerSecond());
  if (decoded.frames_with_ground_truth > 0) {
    const evaluation::DepthErrorEvaluator& e = decoded.depth_error;
    std::printf(
        "decode: depth error over %zu valid pixels: rms %.3f mm, p95 %.3f mm, max %.2f mm; "
        "valid %.2f %% of the %llu pixels seen by camera and projector\n",
        e.errors().count(), e.errors().RmsMm(), e.errors().PercentileMm(0.95), e.errors().MaxMm(),
        100.0 * e.ValidFraction(), static_cast<unsigned long long>(e.both_visible_pixels()));
  } else {
    std::printf("decode: no depth_gt/ in %s: no error statistics\n", options.input.c_str());
  }
  if (!stats_json.empty()) {
    std::ofstream f(stats_json);
    f << decoded.Json().dump(2) << "\n";
    if (!f) throw InputError(stats_json + ": cannot write");
  }
}

}  // namespace

void AddDecodeCommand(CLI::App& app) {
  auto args = std::make_shared<evaluation::DecodeSequenceOptions>();
  auto stats_json = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "decode",
      "Decode a three-step phase-shift fringe sequence into a TUM RGB-D folder (depth + texture)");
  cmd->add_option("--in", args->input,
                  "Fringe sequence folder (camera.json with a \"projector\" block, fringe/)")
      ->required();
  cmd->add_option("--out", args->output, "Output TUM RGB-D folder")->required();
  cmd->add_option("--stats-json", *stats_json,
                  "Write the statistics (frames, rms_mm, p95_mm, valid_fraction)");
  cmd->add_option("--min-modulation", args->decode.min_modulation,
                  "Minimum modulation I'' (grey levels); below -> invalid")
      ->capture_default_str();
  cmd->add_option("--saturation", args->decode.saturation_level,
                  "Saturation level (grey levels); any image at or above -> invalid")
      ->capture_default_str();
  cmd->add_option("--max-unwrap-residual", args->decode.max_unwrap_residual,
                  "Maximum coarse-fine phase residual (radians); above -> invalid")
      ->capture_default_str();
  cmd->add_option("--min-depth", args->decode.min_depth, "Minimum depth (m)")
      ->capture_default_str();
  cmd->add_option("--max-depth", args->decode.max_depth, "Maximum depth (m)")
      ->capture_default_str();
  cmd->callback([args, stats_json]() { RunDecode(*args, *stats_json); });
}

}  // namespace cairn::cli
