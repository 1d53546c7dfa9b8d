#include "cairn/loop_closure/loop_detector.h"

#include <algorithm>
#include <chrono>

#include "cairn/graph/error.h"
#include "stopwatch.h"

namespace cairn {

namespace {
using internal::MsSince;
}  // namespace

const char* ToString(LoopRetrieval retrieval) {
  switch (retrieval) {
    case LoopRetrieval::kFaces:
      return "faces";
    case LoopRetrieval::kBow:
      return "bow";
    case LoopRetrieval::kBoth:
      return "both";
  }
  return "?";
}

std::optional<LoopRetrieval> LoopRetrievalFromString(const std::string& text) {
  if (text == "faces") return LoopRetrieval::kFaces;
  if (text == "bow") return LoopRetrieval::kBow;
  if (text == "both") return LoopRetrieval::kBoth;
  return std::nullopt;
}

LoopDetector::LoopDetector(LoopDetectorOptions options,
                           std::shared_ptr<const BowVocabulary> vocabulary)
    : options_(std::move(options)), vocabulary_(std::move(vocabulary)) {
  if (options_.retrieval != LoopRetrieval::kFaces && !vocabulary_)
    throw InputError(std::string("loop detector: retrieval '") + ToString(options_.retrieval) +
                     "' needs a bag-of-words vocabulary");
}

LoopQueryReport LoopDetector::Process(RobotId robot, int keyframe_id, const Frame& frame,
                                      const FeatureSet& features, const Pose3& T_world_camera,
                                      double path_length_m) {
  const bool use_faces = options_.retrieval != LoopRetrieval::kBow;
  const bool use_bow = options_.retrieval != LoopRetrieval::kFaces;
  LoopQueryReport report;
  report.keyframe_id = keyframe_id;
  auto t0 = std::chrono::steady_clock::now();
  Place place;
  place.robot = robot;
  place.keyframe_id = keyframe_id;
  place.timestamp = frame.timestamp;
  place.T_world_camera = T_world_camera;
  place.path_length_m = path_length_m;
  if (use_faces) {
    FrameFaces faces = ExtractFaces(frame, &features, options_.faces);
    report.faces = faces.report;
    place.faces = std::move(faces.faces);
    for (LandmarkFace& f : place.faces) f.keyframe_id = keyframe_id;
  }
  place.features = features;
  place.cloud_camera = SampleDepthCloud(frame, options_.cloud_stride_px);
  report.faces_ms = MsSince(t0);

  // Candidates: the faces' (with their correspondences) and the bag of words' best scores.
  t0 = std::chrono::steady_clock::now();
  std::vector<PlaceCandidate> candidates;
  std::vector<LoopCandidateReport> reports;
  if (use_faces) {
    for (PlaceCandidate& c : database_.Candidates(place, options_.search)) {
      LoopCandidateReport r;
      r.from_faces = true;
      r.votes = c.votes;
      r.matched_query_faces = c.matched_query_faces;
      candidates.push_back(std::move(c));
      reports.push_back(r);
    }
  }
  cv::Mat bow;
  if (vocabulary_) {
    bow = vocabulary_->Describe(features.descriptors);
    if (use_bow) {
      std::vector<std::pair<double, std::size_t>> scored;
      for (std::size_t i = 0; i < database_.size(); ++i) {
        if (ExcludedAsRecent(place, database_.at(i), options_.search)) continue;
        const double score = BowVocabulary::Score(bow, bow_vectors_[i]);
        if (score >= options_.bow_min_score) scored.emplace_back(score, i);
      }
      std::sort(scored.rbegin(), scored.rend());
      scored.resize(std::min<std::size_t>(scored.size(),
                                          static_cast<std::size_t>(options_.bow_max_candidates)));
      for (const auto& [score, index] : scored) {
        auto existing =
            std::find_if(candidates.begin(), candidates.end(),
                         [index = index](const PlaceCandidate& c) { return c.place == index; });
        if (existing != candidates.end()) {
          reports[static_cast<std::size_t>(existing - candidates.begin())].from_bow = true;
          continue;
        }
        PlaceCandidate c;
        c.place = index;
        candidates.push_back(c);
        LoopCandidateReport r;
        r.from_bow = true;
        reports.push_back(r);
      }
    }
    for (std::size_t k = 0; k < candidates.size(); ++k)
      reports[k].bow_score = BowVocabulary::Score(bow, bow_vectors_[candidates[k].place]);
  }
  report.retrieval_ms = MsSince(t0);

  t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const PlaceCandidate& candidate = candidates[k];
    const Place& other = database_.at(candidate.place);
    LoopCandidateReport& r = reports[k];
    r.place_keyframe_id = other.keyframe_id;
    r.place_robot = other.robot;
    FaceConfiguration configuration;
    if (r.from_faces) {
      configuration =
          ReasonAboutConfiguration(place, other, candidate.correspondences, options_.configuration);
      r.consistent_faces = static_cast<int>(configuration.consistent.size());
    }
    if (r.from_faces && !r.from_bow && !configuration.T_place_query) {
      r.verification.rejection = "inconsistent face configuration";
    } else {
      // Faces that did not give a transform do not gate the bag of words' candidate either.
      if (!configuration.T_place_query) configuration = FaceConfiguration{};
      std::unique_ptr<DescriptorIndex>& index = keypoint_indices_[candidate.place];
      if (!index && !other.features.empty())
        index = std::make_unique<DescriptorIndex>(PlaceKeypointIndex(other));
      r.verification = VerifyLoop(place, other, configuration, options_.verification, index.get());
    }
    report.candidates.push_back(std::move(r));
  }
  const LoopCandidateReport* best = nullptr;
  for (const LoopCandidateReport& r : report.candidates) {
    if (!r.verification.accepted) continue;
    if (!options_.best_only) {
      report.loops.push_back(*r.verification.constraint);
    } else if (!best || r.verification.score > best->verification.score) {
      best = &r;
    }
  }
  if (best) report.loops.push_back(*best->verification.constraint);
  report.verification_ms = MsSince(t0);

  database_.Add(std::move(place));
  keypoint_indices_.emplace_back();
  if (vocabulary_) bow_vectors_.push_back(bow);
  return report;
}

}  // namespace cairn
