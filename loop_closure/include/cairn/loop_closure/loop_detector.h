#pragma once
// The loop detector: each new keyframe becomes a place (faces, keypoints, depth cloud), is
// searched against the earlier places (place_database.h), and each candidate goes through the
// configuration reasoning (face_configuration.h) and the geometric verification
// (loop_verification.h); or, as the baseline, the bag-of-words retrieval (bow_vocabulary.h)
// feeding the same verification; or both. What happened to each candidate is reported, with its
// reason when it was rejected.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cairn/frontend/features.h"
#include "cairn/frontend/frame.h"
#include "cairn/loop_closure/bow_vocabulary.h"
#include "cairn/loop_closure/face_configuration.h"
#include "cairn/loop_closure/face_extraction.h"
#include "cairn/loop_closure/loop_verification.h"
#include "cairn/loop_closure/place_database.h"

namespace cairn {

/// Where the candidates come from.
enum class LoopRetrieval {
  kFaces,  // landmark faces (seed 003): signature search and configuration reasoning
  kBow,    // bag of words: the best tf-idf cosine scores
  kBoth,   // the union of both candidate lists
};
const char* ToString(LoopRetrieval retrieval);  // "faces", "bow", "both"
std::optional<LoopRetrieval> LoopRetrievalFromString(const std::string& text);

struct LoopDetectorOptions {
  LoopRetrieval retrieval = LoopRetrieval::kFaces;
  FaceExtractionOptions faces;
  PlaceSearchOptions search;
  FaceConfigurationOptions configuration;
  LoopVerificationOptions verification;
  int bow_max_candidates = 3;   // bag of words: the best places by score ...
  double bow_min_score = 0.05;  // ... with at least this cosine, in [0, 1]
  int cloud_stride_px = 8;      // depth cloud of a place: every 8th pixel and row (4800 at 640x480)
  // Accept at most one loop per query (the best verified by score).
  bool best_only = true;
};

struct LoopCandidateReport {
  int place_keyframe_id = 0;
  RobotId place_robot = 0;
  bool from_faces = false, from_bow = false;  // which retrieval proposed it
  double votes = 0.0;                         // faces
  double bow_score = 0.0;                     // bag of words (when it has a vocabulary)
  int matched_query_faces = 0;
  int consistent_faces = 0;
  LoopVerification verification;  // rejection "" and accepted: a loop
};

struct LoopQueryReport {
  int keyframe_id = 0;
  FaceExtractionReport faces;
  std::vector<LoopCandidateReport> candidates;  // best votes first
  std::vector<Constraint3> loops;               // accepted (at most one with best_only)
  // faces_ms: the faces and the place's keypoints and depth cloud (the cloud alone for kBow).
  double faces_ms = 0.0, retrieval_ms = 0.0, verification_ms = 0.0;
};

class LoopDetector {
 public:
  /// `vocabulary`: needed by LoopRetrieval::kBow and kBoth (InputError without it).
  explicit LoopDetector(LoopDetectorOptions options = {},
                        std::shared_ptr<const BowVocabulary> vocabulary = nullptr);

  /// Makes a place of the keyframe (its frame with colour and depth, its frontend keypoints with
  /// 3D points, the odometry's pose and the robot's path length so far), looks for loops to
  /// earlier places, then adds it to the database.
  LoopQueryReport Process(RobotId robot, int keyframe_id, const Frame& frame,
                          const FeatureSet& features, const Pose3& T_world_camera,
                          double path_length_m);

  const PlaceDatabase& Database() const { return database_; }
  const LoopDetectorOptions& Options() const { return options_; }

 private:
  LoopDetectorOptions options_;
  std::shared_ptr<const BowVocabulary> vocabulary_;
  PlaceDatabase database_;
  std::vector<cv::Mat> bow_vectors_;  // per place, when there is a vocabulary
  // Per place, built the first time it is a candidate (PlaceKeypointIndex): the descriptor
  // matching is most of a verification's time, building the index most of the matching's.
  std::vector<std::unique_ptr<DescriptorIndex>> keypoint_indices_;
};

}  // namespace cairn
