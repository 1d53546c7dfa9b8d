#pragma once
// Loop-closure evaluation (`cairn loops eval`): the frontend's keyframing over a recorded
// sequence, the loop detector on every keyframe, and, with ground-truth poses, the true loops and
// the detector's precision and recall against them (the convention of DBoW2's and RTAB-Map's
// evaluations: the queries with at least one true loop are the positives).
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "cairn/frontend/camera.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/visual_odometry.h"
#include "cairn/graph/pose.h"
#include "cairn/graph/trajectory.h"
#include "cairn/loop_closure/loop_detector.h"

namespace cairn::evaluation {

struct TrueLoopOptions {
  // Keyframes i < j are a true loop when at least this share of i's valid depth pixels, moved
  // into j's camera by the true poses, land in j's image at a consistent depth ...
  double min_overlap = 0.3;
  // ... and at least this much travelled path (true positions, metres) separates them.
  double min_path_m = 1.5;
  double depth_tolerance_m = 0.05;  // |z - z_j| within absolute + relative * z
  double depth_tolerance_relative = 0.05;
  int stride_px = 8;  // i's pixels tested: every stride-th of every stride-th row
};

/// What the truth needs of one keyframe: its true pose, the true path length up to it, its depth
/// points (camera frame) and its depth image subsampled by `stride_px` / 2 (nearest).
struct KeyframeTruth {
  int keyframe_id = 0;
  Pose3 T_world_camera;
  double path_length_m = 0.0;
  std::vector<Eigen::Vector3d> points_camera;
  cv::Mat depth_small;  // CV_32F, every (stride / 2)-th pixel
  int depth_step = 4;
  PinholeCamera camera;
};

KeyframeTruth MakeKeyframeTruth(int keyframe_id, const Frame& frame, const Pose3& T_world_camera,
                                double path_length_m, const TrueLoopOptions& options = {});

/// The share of a's depth points that land in b's image at a consistent depth.
double DepthOverlap(const KeyframeTruth& a, const KeyframeTruth& b,
                    const TrueLoopOptions& options = {});

/// For each keyframe j (by position), the positions i < j that are true loops of it.
std::vector<std::vector<int>> TrueLoops(const std::vector<KeyframeTruth>& keyframes,
                                        const TrueLoopOptions& options = {});

struct LoopEvaluationOptions {
  OdometryMode mode = OdometryMode::kSift;
  // The methods evaluated side by side on the same keyframes, each its own detector with
  // `detector`'s options and its retrieval; kBow and kBoth need `vocabulary`.
  std::vector<LoopRetrieval> methods = {LoopRetrieval::kFaces};
  std::shared_ptr<const BowVocabulary> vocabulary;
  LoopDetectorOptions detector;
  TrueLoopOptions truth;
  // Ground truth from this TUM trajectory (nearest stamp within 0.02 s) instead of the source's.
  std::optional<Trajectory> ground_truth;
  std::size_t max_frames = 0;  // 0: all
  // Progress: frames done, frames in all (0 if unknown), keyframes so far.
  std::function<void(std::size_t, std::size_t, std::size_t)> progress;
};

struct AcceptedLoop {
  int query_keyframe = 0;
  int place_keyframe = 0;
  double score = 0.0;
  Pose3 T_place_query;
  std::optional<bool> correct;                                    // with truth: a true loop
  std::optional<double> translation_error_m, rotation_error_deg;  // against the true relative pose
};

/// One candidate a detector verified (or rejected before verification), for --candidates-out.
struct CandidateRecord {
  int query_keyframe = 0, place_keyframe = 0;
  LoopCandidateReport report;
  std::optional<double> true_overlap;  // with truth: the depth overlap of the two views
};

struct PrecisionRecallPoint {
  double threshold = 0.0;  // accept loops with score >= threshold
  double precision = 1.0, recall = 0.0;
};

struct LoopMethodResult {
  std::string method;  // "faces", "bow", "both"
  int keyframes = 0;
  int queries_with_true_loop = 0;  // with truth
  int accepted = 0, true_positives = 0, false_positives = 0;
  double precision = 0.0, recall = 0.0, recall_at_full_precision = 0.0;
  // Over the accepted true loops: RMS translation (m) and rotation (deg) error.
  double loop_translation_error_m = 0.0, loop_rotation_error_deg = 0.0;
  double faces_ms = 0.0, retrieval_ms = 0.0, verification_ms = 0.0;  // per keyframe (mean)
  double verification_ms_per_candidate = 0.0;
  int candidates = 0;
  std::map<std::string, int> rejections;  // reason -> candidates
  FaceExtractionReport faces;             // summed over the keyframes
  std::vector<AcceptedLoop> loops;
  std::vector<PrecisionRecallPoint> curve;  // by decreasing threshold
  std::vector<CandidateRecord> candidate_records;
};

struct LoopEvaluation {
  std::string sequence;
  std::size_t frames = 0;
  int keyframes = 0;
  int frames_without_depth = 0;
  bool has_truth = false;
  int true_loop_pairs = 0;
  std::vector<LoopMethodResult> methods;
};

/// A bag-of-words vocabulary from the keypoints of every `every`-th frame of `source` (the
/// features of `mode`'s odometry). Throws InputError when the source gives too few descriptors.
BowVocabulary TrainVocabulary(FrameSource& source, OdometryMode mode, int every,
                              const BowTrainingOptions& options = {});

/// Runs the evaluation over `source`. Throws InputError when the source yields no frame or
/// when the ground truth does not cover a keyframe (truth is then dropped only if none at all).
LoopEvaluation EvaluateLoops(FrameSource& source, const LoopEvaluationOptions& options = {});

nlohmann::json ToJson(const LoopEvaluation& evaluation);

/// One JSON object per candidate of every method (method, query and place keyframes, which
/// retrieval proposed it, votes, consistent faces, bag-of-words score, inliers, ICP residual,
/// overlap, accepted or the reason and its details, and with truth the true overlap).
std::vector<nlohmann::json> CandidateLines(const LoopEvaluation& evaluation);

/// Each method's precision-recall curve with its operating point marked (needs truth).
void WritePrecisionRecallSvg(const LoopEvaluation& evaluation, const std::string& path);

}  // namespace cairn::evaluation
