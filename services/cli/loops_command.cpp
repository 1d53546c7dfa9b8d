// cairn loops eval --tum DIR [--gt FILE] [--method LIST] [--vocabulary FILE] [--json FILE]
//   [--plot FILE.svg] [--mode sift|orb] [--max-frames N]: the frontend's keyframing over a
// TUM-layout folder, the loop detectors (landmark faces, seed 003; the bag-of-words baseline; both
// combined) on every keyframe, side by side, and with ground truth their precision and recall
// against the true loops (evaluation/loop_evaluation.h).
// cairn loops vocabulary --tum DIR -o FILE [--mode] [--words K] [--every N]: trains the
// bag-of-words vocabulary on another sequence.

#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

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
  std::string vocabulary;
  std::string json;
  std::string plot;
  std::string candidates_out;
  std::string intrinsics;
  std::string mode = "sift";
  std::string colour_space = "rgb";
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
  options.detector.faces.regions.colour_space =
      *RegionColourSpaceFromString(args.colour_space);  // --colour-space: IsMember
  options.methods.clear();
  std::stringstream list(args.method);
  for (std::string name; std::getline(list, name, ',');) {
    const std::optional<LoopRetrieval> method = LoopRetrievalFromString(name);
    if (!method) throw InputError("--method: '" + name + "' is not faces, bow or both");
    options.methods.push_back(*method);
  }
  if (!args.vocabulary.empty())
    options.vocabulary =
        std::make_shared<const BowVocabulary>(BowVocabulary::Load(args.vocabulary));
  for (LoopRetrieval m : options.methods)
    if (m != LoopRetrieval::kFaces && !options.vocabulary)
      throw InputError(std::string("--method ") + ToString(m) +
                       " needs --vocabulary (cairn loops vocabulary trains one)");
  if (!args.gt.empty()) {
    TumReadOptions read;
    read.duplicates = DuplicateTimestamps::kKeepLast;
    options.ground_truth = ReadTumTrajectory(args.gt, read);
  }
  if (!args.quiet && StderrIsTerminal()) {
    options.progress = [](std::size_t done, std::size_t total, std::size_t keyframes) {
      ProgressLine(ProgressBar("loops", done, total) + "  " + std::to_string(keyframes) +
                   " keyframes");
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
  if (!args.candidates_out.empty()) {
    CheckedOutputFile file(args.candidates_out);
    for (const auto& line : evaluation::CandidateLines(result))
      file.stream() << line.dump() << "\n";
    file.Close();
  }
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

struct VocabularyArgs {
  std::string tum;
  std::string out;
  std::string intrinsics;
  std::string mode = "sift";
  int words = 500;
  int every = 5;
};

void RunVocabulary(const VocabularyArgs& args) {
  TumRgbdOptions source_options;
  source_options.intrinsics = args.intrinsics;
  TumRgbdSource source(args.tum, source_options);
  BowTrainingOptions training;
  training.words = args.words;
  const BowVocabulary vocabulary =
      evaluation::TrainVocabulary(source, *OdometryModeFromString(args.mode), args.every, training);
  vocabulary.Save(args.out);
  std::cout << "vocabulary: " << vocabulary.Words() << " words from every " << args.every
            << "th frame of " << args.tum << " (" << args.mode << ") -> " << args.out << "\n";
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
  cmd->add_option("--method", args->method,
                  "Comma-separated, evaluated side by side: faces (landmark faces, seed 003), bow "
                  "(bag of words), both (their candidates combined)")
      ->capture_default_str();
  cmd->add_option("--vocabulary", args->vocabulary,
                  "Bag-of-words vocabulary (cairn loops vocabulary) for bow and both");
  cmd->add_option("--json", args->json, "Results as JSON (one object per method under methods)");
  cmd->add_option("--plot", args->plot, "Precision-recall curve (SVG)");
  cmd->add_option("--candidates-out", args->candidates_out,
                  "Every candidate with its evidence and decision (JSON lines)");
  cmd->add_option("--intrinsics", args->intrinsics,
                  "fr1, fr2, fr3, ros-default or a camera.json (default: as cairn odometry)");
  cmd->add_option("--mode", args->mode, "The frontend's keypoints: sift or orb")
      ->capture_default_str()
      ->check(CLI::IsMember({"sift", "orb"}));
  cmd->add_option("--colour-space", args->colour_space,
                  "The faces' colour regions: rgb (seed 003) or chroma (CIELab a, b and a quarter "
                  "of L, less sensitive to shading)")
      ->capture_default_str()
      ->check(CLI::IsMember({"rgb", "chroma"}));
  cmd->add_option("--max-frames", args->max_frames, "Stop after N frames (0 = all)");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress and no summary");
  cmd->callback([args]() { RunLoopsEval(*args); });

  auto vocabulary_args = std::make_shared<VocabularyArgs>();
  CLI::App* vocabulary = loops->add_subcommand(
      "vocabulary",
      "Train the bag-of-words vocabulary on a TUM RGB-D folder (not the evaluated one)");
  vocabulary->add_option("--tum", vocabulary_args->tum, "TUM-layout folder to train on")
      ->required();
  vocabulary->add_option("-o,--out", vocabulary_args->out, "Vocabulary file (.yml or .xml)")
      ->required();
  vocabulary->add_option("--intrinsics", vocabulary_args->intrinsics,
                         "fr1, fr2, fr3, ros-default or a camera.json");
  vocabulary->add_option("--mode", vocabulary_args->mode, "The keypoints: sift or orb")
      ->capture_default_str()
      ->check(CLI::IsMember({"sift", "orb"}));
  vocabulary->add_option("--words", vocabulary_args->words, "Visual words (k-means clusters)")
      ->capture_default_str()
      ->check(CLI::Range(2, 100000));
  vocabulary->add_option("--every", vocabulary_args->every, "Use every n-th frame")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  vocabulary->callback([vocabulary_args]() { RunVocabulary(*vocabulary_args); });
}

}  // namespace cairn::cli
