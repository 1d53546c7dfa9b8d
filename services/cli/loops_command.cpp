// cairn loops eval --tum DIR [--gt FILE] [--method faces] [--json FILE] [--plot FILE.svg]
//   [--mode sift|orb] [--max-frames N]: the frontend's keyframing over a TUM-layout folder, the
// loop detector (landmark faces, seed 003) on every keyframe, and with ground truth its precision
// and recall against the true loops (evaluation/loop_evaluation.h).

#include <iostream>
#include <sstream>
#include <string>

#include "cairn/evaluation/loop_evaluation.h"
#include "cairn/frontend/tum_rgbd_source.h"
#include "cairn/graph/checked_output_file.h"
#include "cairn/graph/error.h"
#include "cli/commands.h"
#include "cli/terminal.h"

namespace cairn::cli {
namespace {

struct LoopsEvalArgs {
  std::string tum;
  std::string gt;
  std::string method = "faces";
  std::string json;
  std::string plot;
  std::string intrinsics;
  std::string mode = "sift";
  std::size_t max_frames = 0;
  bool quiet = false;
};

void RunLoopsEval(const LoopsEvalArgs& args) {
  TumRgbdOptions source_options;
  source_options.intrinsics = args.intrinsics;
  TumRgbdSource source(args.tum, source_options);
  evaluation::LoopEvaluationOptions options;
  options.mode = *OdometryModeFromString(args.mode);  // --mode: IsMember
  options.max_frames = args.max_frames;
  if (!args.gt.empty()) {
    TumReadOptions read;
    read.duplicates = DuplicateTimestamps::kKeepLast;
    options.ground_truth = ReadTumTrajectory(args.gt, read);
  }
  if (!args.quiet && StderrIsTerminal()) {
    options.progress = [](std::size_t done, std::size_t total, std::size_t keyframes) {
      std::ostringstream line;
      const int width = 30;
      const int filled = total > 0 ? static_cast<int>(width * done / total) : 0;
      line << "loops [" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
           << done << "/" << total << "  " << keyframes << " keyframes";
      ProgressLine(line.str());
    };
  }
  evaluation::LoopEvaluation result = evaluation::EvaluateLoops(source, options);
  if (options.progress) EndProgress();
  result.sequence = args.tum;
  if (!args.json.empty()) {
    CheckedOutputFile file(args.json);
    file.stream() << evaluation::ToJson(result).dump(2) << "\n";
    file.Close();
  }
  if (!args.plot.empty()) evaluation::WritePrecisionRecallSvg(result, args.plot);
  if (args.quiet) return;
  for (const evaluation::LoopMethodResult& m : result.methods) {
    std::cout << "loops (" << m.method << "): " << result.frames << " frames, " << m.keyframes
              << " keyframes, " << m.candidates << " candidates, " << m.accepted
              << " loops accepted";
    if (result.has_truth) {
      std::cout << "; " << m.queries_with_true_loop << " keyframes with a true loop, "
                << m.true_positives << " true and " << m.false_positives
                << " false positives, precision " << m.precision << ", recall " << m.recall
                << ", recall at 100 % precision " << m.recall_at_full_precision;
    } else {
      std::cout << "; no ground truth: the loops cannot be scored";
    }
    std::cout << "\n";
    for (const evaluation::AcceptedLoop& a : m.loops) {
      std::cout << "  loop keyframe " << a.query_keyframe << " -> " << a.place_keyframe
                << " (score " << a.score << ")";
      if (a.correct)
        std::cout << (*a.correct ? " true" : " FALSE") << ", error " << *a.translation_error_m
                  << " m / " << *a.rotation_error_deg << " deg";
      std::cout << "\n";
    }
  }
}

}  // namespace

void AddLoopsCommand(CLI::App& app) {
  CLI::App* loops = app.add_subcommand("loops", "Loop closure: evaluate the detector");
  loops->require_subcommand(1);
  auto args = std::make_shared<LoopsEvalArgs>();
  CLI::App* cmd = loops->add_subcommand(
      "eval", "Keyframes of a TUM RGB-D folder through the loop detector, scored against truth");
  cmd->add_option("--tum", args->tum, "TUM-layout folder (rgb.txt, depth.txt; `cairn synth`)")
      ->required();
  cmd->add_option("--gt", args->gt,
                  "Ground-truth trajectory (TUM format; default: the folder's groundtruth.txt)");
  cmd->add_option("--method", args->method, "faces (landmark faces, seed 003)")
      ->capture_default_str()
      ->check(CLI::IsMember({"faces"}));
  cmd->add_option("--json", args->json, "Results as JSON (one object per method under methods)");
  cmd->add_option("--plot", args->plot, "Precision-recall curve (SVG)");
  cmd->add_option("--intrinsics", args->intrinsics,
                  "fr1, fr2, fr3, ros-default or a camera.json (default: as cairn odometry)");
  cmd->add_option("--mode", args->mode, "The frontend's keypoints: sift or orb")
      ->capture_default_str()
      ->check(CLI::IsMember({"sift", "orb"}));
  cmd->add_option("--max-frames", args->max_frames, "Stop after N frames (0 = all)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress and no summary");
  cmd->callback([args]() { RunLoopsEval(*args); });
}

}  // namespace cairn::cli
