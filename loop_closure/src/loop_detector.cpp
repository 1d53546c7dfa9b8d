#include "cairn/loop_closure/loop_detector.h"

#include <algorithm>
#include <chrono>

namespace cairn {

namespace {
double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

LoopDetector::LoopDetector(LoopDetectorOptions options) : options_(std::move(options)) {}

LoopQueryReport LoopDetector::Process(RobotId robot, int keyframe_id, const Frame& frame,
                                      const FeatureSet& features, const Pose3& T_world_camera,
                                      double path_length_m) {
  LoopQueryReport report;
  report.keyframe_id = keyframe_id;
  auto t0 = std::chrono::steady_clock::now();
  FrameFaces faces = ExtractFaces(frame, &features, options_.faces);
  report.faces = faces.report;
  Place place;
  place.robot = robot;
  place.keyframe_id = keyframe_id;
  place.timestamp = frame.timestamp;
  place.T_world_camera = T_world_camera;
  place.path_length_m = path_length_m;
  place.faces = std::move(faces.faces);
  for (LandmarkFace& f : place.faces) f.keyframe_id = keyframe_id;
  place.features = features;
  place.cloud_camera = SampleDepthCloud(frame, options_.cloud_stride_px);
  report.faces_ms = MsSince(t0);

  t0 = std::chrono::steady_clock::now();
  const std::vector<PlaceCandidate> candidates = database_.Candidates(place, options_.search);
  report.retrieval_ms = MsSince(t0);

  t0 = std::chrono::steady_clock::now();
  const LoopCandidateReport* best = nullptr;
  for (const PlaceCandidate& candidate : candidates) {
    const Place& other = database_.at(candidate.place);
    LoopCandidateReport r;
    r.place_keyframe_id = other.keyframe_id;
    r.place_robot = other.robot;
    r.votes = candidate.votes;
    r.matched_query_faces = candidate.matched_query_faces;
    const FaceConfiguration configuration =
        ReasonAboutConfiguration(place, other, candidate.correspondences, options_.configuration);
    r.consistent_faces = static_cast<int>(configuration.consistent.size());
    if (!configuration.T_place_query) {
      r.verification.rejection = "inconsistent face configuration";
    } else {
      r.verification = VerifyLoop(place, other, configuration, options_.verification);
    }
    report.candidates.push_back(std::move(r));
  }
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
  return report;
}

}  // namespace cairn
