#include "cairn/evaluation/loop_evaluation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "cairn/evaluation/svg_plot.h"
#include "cairn/frontend/features.h"
#include "cairn/frontend/odometry_observer.h"
#include "cairn/graph/error.h"

namespace cairn::evaluation {

namespace {

constexpr double kPi = 3.14159265358979323846;

double RotationAngleDeg(const Eigen::Quaterniond& q) {
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())) * 180.0 / kPi;
}

// Keeps the keyframe the odometry made of the last frame (its keypoints with 3D points).
class KeyframeCatcher : public OdometryObserver {
 public:
  void OnFrame(const OdometryStep& step) override {
    if (!step.result.is_keyframe) return;
    features = step.current.features;
    caught = true;
  }
  bool caught = false;
  FeatureSet features;
};

// The pose of `trajectory` nearest to `stamp`, within `window` seconds.
std::optional<Pose3> NearestPose(const Trajectory& trajectory, double stamp, double window) {
  const auto it = std::lower_bound(trajectory.begin(), trajectory.end(), stamp,
                                   [](const StampedPose& p, double t) { return p.timestamp < t; });
  const StampedPose* best = nullptr;
  if (it != trajectory.end()) best = &*it;
  if (it != trajectory.begin()) {
    const StampedPose& before = *(it - 1);
    if (!best || stamp - before.timestamp < best->timestamp - stamp) best = &before;
  }
  if (!best || std::abs(best->timestamp - stamp) > window) return std::nullopt;
  return best->T_world_body;
}

}  // namespace

KeyframeTruth MakeKeyframeTruth(int keyframe_id, const Frame& frame, const Pose3& T_world_camera,
                                double path_length_m, const TrueLoopOptions& options) {
  if (options.stride_px < 2) throw InputError("true loops: stride_px must be >= 2");
  KeyframeTruth t;
  t.keyframe_id = keyframe_id;
  t.T_world_camera = T_world_camera;
  t.path_length_m = path_length_m;
  t.camera = frame.camera;
  t.depth_step = options.stride_px / 2;
  if (frame.depth.empty()) return t;
  const cv::Mat valid = frame.ValidMask();
  for (int v = options.stride_px / 2; v < frame.depth.rows; v += options.stride_px)
    for (int u = options.stride_px / 2; u < frame.depth.cols; u += options.stride_px)
      if (valid.at<unsigned char>(v, u))
        t.points_camera.push_back(frame.camera.Backproject(u, v, frame.depth.at<float>(v, u)));
  const int step = t.depth_step;
  t.depth_small = cv::Mat((frame.depth.rows + step - 1) / step,
                          (frame.depth.cols + step - 1) / step, CV_32F, cv::Scalar(0));
  for (int v = 0; v < t.depth_small.rows; ++v)
    for (int u = 0; u < t.depth_small.cols; ++u)
      if (valid.at<unsigned char>(v * step, u * step))
        t.depth_small.at<float>(v, u) = frame.depth.at<float>(v * step, u * step);
  return t;
}

double DepthOverlap(const KeyframeTruth& a, const KeyframeTruth& b,
                    const TrueLoopOptions& options) {
  if (a.points_camera.empty() || b.depth_small.empty()) return 0.0;
  const Pose3 T_b_a = b.T_world_camera.inverse() * a.T_world_camera;
  std::size_t consistent = 0;
  for (const Eigen::Vector3d& p_a : a.points_camera) {
    const Eigen::Vector3d p = T_b_a * p_a;
    if (!(p.z() > 0.1)) continue;
    const Eigen::Vector2d pixel = b.camera.Project(p);
    const int u = static_cast<int>(std::lround(pixel.x() / b.depth_step));
    const int v = static_cast<int>(std::lround(pixel.y() / b.depth_step));
    if (u < 0 || v < 0 || u >= b.depth_small.cols || v >= b.depth_small.rows) continue;
    const float z = b.depth_small.at<float>(v, u);
    if (!(z > 0.0F)) continue;
    if (std::abs(z - p.z()) <= options.depth_tolerance_m + options.depth_tolerance_relative * p.z())
      ++consistent;
  }
  return static_cast<double>(consistent) / static_cast<double>(a.points_camera.size());
}

std::vector<std::vector<int>> TrueLoops(const std::vector<KeyframeTruth>& keyframes,
                                        const TrueLoopOptions& options) {
  std::vector<std::vector<int>> loops(keyframes.size());
  for (std::size_t j = 0; j < keyframes.size(); ++j)
    for (std::size_t i = 0; i < j; ++i) {
      if (keyframes[j].path_length_m - keyframes[i].path_length_m < options.min_path_m) continue;
      // Beyond the depth range of either camera nothing can overlap.
      if ((keyframes[j].T_world_camera.translation - keyframes[i].T_world_camera.translation)
              .norm() > 8.0)
        continue;
      if (DepthOverlap(keyframes[i], keyframes[j], options) >= options.min_overlap)
        loops[j].push_back(static_cast<int>(i));
    }
  return loops;
}

BowVocabulary TrainVocabulary(FrameSource& source, OdometryMode mode, int every,
                              const BowTrainingOptions& options) {
  if (every < 1) throw InputError("vocabulary: every must be >= 1");
  const FeatureDetector detector(OdometryOptions::ForMode(mode).IntensityFeatureOptions());
  std::vector<cv::Mat> descriptors;
  std::size_t index = 0;
  while (auto frame = source.Next()) {
    if (index++ % static_cast<std::size_t>(every) != 0) continue;
    const FeatureSet f =
        detector.Detect(IntensityImage(*frame), cv::Mat(), frame->depth,
                        frame->depth.empty() ? cv::Mat() : frame->ValidMask(), frame->camera);
    if (!f.descriptors.empty()) descriptors.push_back(f.descriptors);
  }
  return BowVocabulary::Train(descriptors, options);
}

namespace {

// One method's figures from its detector's reports and, when there is truth, the true loops.
LoopMethodResult Summarise(const std::string& method, const std::vector<LoopQueryReport>& queries,
                           const std::vector<KeyframeTruth>* truths,
                           const std::vector<std::vector<int>>* true_loops,
                           const TrueLoopOptions& truth_options) {
  LoopMethodResult m;
  m.method = method;
  m.keyframes = static_cast<int>(queries.size());
  for (const LoopQueryReport& q : queries) {
    m.faces_ms += q.faces_ms;
    m.retrieval_ms += q.retrieval_ms;
    m.verification_ms += q.verification_ms;
    m.faces.regions += q.faces.regions;
    m.faces.dropped_small += q.faces.dropped_small;
    m.faces.without_depth += q.faces.without_depth;
    m.faces.not_planar += q.faces.not_planar;
    m.faces.oblique += q.faces.oblique;
    m.faces.faces += q.faces.faces;
    for (const LoopCandidateReport& c : q.candidates) {
      ++m.candidates;
      if (!c.verification.accepted) ++m.rejections[c.verification.rejection];
      m.candidate_records.push_back({q.keyframe_id, c.place_keyframe_id, c, std::nullopt});
    }
    for (const Constraint3& loop : q.loops) {
      AcceptedLoop a;
      a.query_keyframe = static_cast<int>(loop.to);
      a.place_keyframe = static_cast<int>(loop.from);
      a.T_place_query = loop.T_from_to;
      for (const LoopCandidateReport& c : q.candidates)
        if (c.verification.accepted && c.place_keyframe_id == a.place_keyframe)
          a.score = c.verification.score;
      m.loops.push_back(a);
    }
  }
  if (m.candidates > 0) m.verification_ms_per_candidate = m.verification_ms / m.candidates;
  if (m.keyframes > 0) {
    m.faces_ms /= m.keyframes;
    m.retrieval_ms /= m.keyframes;
    m.verification_ms /= m.keyframes;
  }
  m.accepted = static_cast<int>(m.loops.size());
  if (!truths) return m;

  std::map<int, std::size_t> position;
  for (std::size_t i = 0; i < truths->size(); ++i) position[(*truths)[i].keyframe_id] = i;
  std::set<int> positives;
  for (std::size_t j = 0; j < true_loops->size(); ++j)
    if (!(*true_loops)[j].empty()) positives.insert((*truths)[j].keyframe_id);
  m.queries_with_true_loop = static_cast<int>(positives.size());
  for (CandidateRecord& c : m.candidate_records)
    c.true_overlap = DepthOverlap((*truths)[position.at(c.place_keyframe)],
                                  (*truths)[position.at(c.query_keyframe)], truth_options);
  double squared_t = 0.0, squared_r = 0.0;
  for (AcceptedLoop& a : m.loops) {
    const KeyframeTruth& q = (*truths)[position.at(a.query_keyframe)];
    const KeyframeTruth& p = (*truths)[position.at(a.place_keyframe)];
    // Correct: the views overlap by the truth's rule (whatever the path between them).
    a.correct = DepthOverlap(p, q, truth_options) >= truth_options.min_overlap;
    const Pose3 truth = p.T_world_camera.inverse() * q.T_world_camera;
    const Pose3 error = truth.inverse() * a.T_place_query;
    a.translation_error_m = error.translation.norm();
    a.rotation_error_deg = RotationAngleDeg(error.rotation);
    if (*a.correct) {
      ++m.true_positives;
      squared_t += *a.translation_error_m * *a.translation_error_m;
      squared_r += *a.rotation_error_deg * *a.rotation_error_deg;
    } else {
      ++m.false_positives;
    }
  }
  if (m.true_positives > 0) {
    m.loop_translation_error_m = std::sqrt(squared_t / m.true_positives);
    m.loop_rotation_error_deg = std::sqrt(squared_r / m.true_positives);
  }
  auto recall_of = [&](double threshold) {
    std::set<int> found;
    for (const AcceptedLoop& a : m.loops)
      if (a.score >= threshold && *a.correct && positives.count(a.query_keyframe))
        found.insert(a.query_keyframe);
    return positives.empty() ? 0.0 : static_cast<double>(found.size()) / positives.size();
  };
  m.precision = m.accepted ? static_cast<double>(m.true_positives) / m.accepted : 1.0;
  m.recall = recall_of(-1e300);
  std::set<double> thresholds;
  for (const AcceptedLoop& a : m.loops) thresholds.insert(a.score);
  for (auto it = thresholds.rbegin(); it != thresholds.rend(); ++it) {
    int accepted = 0, correct = 0;
    for (const AcceptedLoop& a : m.loops)
      if (a.score >= *it) {
        ++accepted;
        correct += *a.correct ? 1 : 0;
      }
    const PrecisionRecallPoint point{*it, static_cast<double>(correct) / accepted, recall_of(*it)};
    m.curve.push_back(point);
    if (point.precision >= 1.0)
      m.recall_at_full_precision = std::max(m.recall_at_full_precision, point.recall);
  }
  return m;
}

}  // namespace

LoopEvaluation EvaluateLoops(FrameSource& source, const LoopEvaluationOptions& options) {
  if (options.methods.empty()) throw InputError("loops eval: no method");
  LoopEvaluation out;
  VisualOdometry odometry(OdometryOptions::ForMode(options.mode));
  KeyframeCatcher catcher;
  odometry.AddObserver(&catcher);
  std::vector<LoopDetector> detectors;
  for (LoopRetrieval method : options.methods) {
    LoopDetectorOptions o = options.detector;
    o.retrieval = method;
    detectors.emplace_back(o, method == LoopRetrieval::kFaces ? nullptr : options.vocabulary);
  }
  std::vector<std::vector<LoopQueryReport>> queries(detectors.size());

  std::vector<KeyframeTruth> truths;
  bool every_keyframe_has_truth = true;
  std::optional<Pose3> previous_true, previous_estimate;
  double true_path = 0.0, estimated_path = 0.0;
  int keyframes = 0;
  const std::size_t total = source.Size();
  while (auto frame = source.Next()) {
    if (options.max_frames && out.frames >= options.max_frames) break;
    ++out.frames;
    if (frame->depth.empty()) ++out.frames_without_depth;
    std::optional<Pose3> true_pose;
    if (options.ground_truth) {
      true_pose = NearestPose(*options.ground_truth, frame->timestamp, 0.02);
    } else if (const FrameTruth* t = source.LastTruth(); t && t->T_world_camera) {
      true_pose = *t->T_world_camera;
    }
    if (true_pose) {
      if (previous_true) true_path += (true_pose->translation - previous_true->translation).norm();
      previous_true = true_pose;
    }
    catcher.caught = false;
    const OdometryFrameResult result = odometry.Process(*frame);
    if (previous_estimate)
      estimated_path += (result.T_world_camera.translation - previous_estimate->translation).norm();
    previous_estimate = result.T_world_camera;
    if (catcher.caught) {
      ++keyframes;
      const int id = result.keyframe_id;
      for (std::size_t d = 0; d < detectors.size(); ++d)
        queries[d].push_back(detectors[d].Process(0, id, *frame, catcher.features,
                                                  result.T_world_camera, estimated_path));
      if (true_pose) {
        truths.push_back(MakeKeyframeTruth(id, *frame, *true_pose, true_path, options.truth));
      } else {
        if (options.ground_truth)
          throw InputError("loops eval: the ground truth has no pose within 0.02 s of keyframe " +
                           std::to_string(id) + " (" + frame->source + ")");
        every_keyframe_has_truth = false;
      }
    }
    if (options.progress) options.progress(out.frames, total, static_cast<std::size_t>(keyframes));
  }
  if (out.frames == 0) throw InputError("loops eval: the sequence has no frames");
  out.keyframes = keyframes;
  out.has_truth = every_keyframe_has_truth && !truths.empty();
  std::vector<std::vector<int>> true_loops;
  if (out.has_truth) {
    true_loops = TrueLoops(truths, options.truth);
    for (const auto& l : true_loops) out.true_loop_pairs += static_cast<int>(l.size());
  }
  for (std::size_t d = 0; d < detectors.size(); ++d)
    out.methods.push_back(Summarise(ToString(options.methods[d]), queries[d],
                                    out.has_truth ? &truths : nullptr,
                                    out.has_truth ? &true_loops : nullptr, options.truth));
  return out;
}

nlohmann::json ToJson(const LoopEvaluation& e) {
  nlohmann::json j;
  j["sequence"] = e.sequence;
  j["frames"] = e.frames;
  j["keyframes"] = e.keyframes;
  j["frames_without_depth"] = e.frames_without_depth;
  j["has_ground_truth"] = e.has_truth;
  if (e.has_truth) j["true_loop_pairs"] = e.true_loop_pairs;
  j["methods"] = nlohmann::json::object();
  for (const LoopMethodResult& m : e.methods) {
    nlohmann::json r;
    r["keyframes"] = m.keyframes;
    r["accepted"] = m.accepted;
    if (e.has_truth) {
      r["queries_with_true_loop"] = m.queries_with_true_loop;
      r["true_positives"] = m.true_positives;
      r["false_positives"] = m.false_positives;
      r["precision"] = m.precision;
      r["recall"] = m.recall;
      r["recall_at_full_precision"] = m.recall_at_full_precision;
      if (m.true_positives > 0) {
        r["loop_translation_error_m"] = m.loop_translation_error_m;
        r["loop_rotation_error_deg"] = m.loop_rotation_error_deg;
      } else {
        r["loop_translation_error_m"] = nullptr;
        r["loop_rotation_error_deg"] = nullptr;
      }
    }
    r["ms_per_keyframe"] = {
        {"faces", m.faces_ms}, {"retrieval", m.retrieval_ms}, {"verification", m.verification_ms}};
    r["verification_ms_per_candidate"] = m.verification_ms_per_candidate;
    r["candidates"] = m.candidates;
    r["rejections"] = m.rejections;
    r["faces"] = {{"regions", m.faces.regions},
                  {"dropped_small", m.faces.dropped_small},
                  {"without_depth", m.faces.without_depth},
                  {"not_planar", m.faces.not_planar},
                  {"oblique", m.faces.oblique},
                  {"faces", m.faces.faces}};
    nlohmann::json loops = nlohmann::json::array();
    for (const AcceptedLoop& a : m.loops) {
      nlohmann::json l{{"query_keyframe", a.query_keyframe},
                       {"place_keyframe", a.place_keyframe},
                       {"score", a.score}};
      if (a.correct) {
        l["correct"] = *a.correct;
        l["translation_error_m"] = *a.translation_error_m;
        l["rotation_error_deg"] = *a.rotation_error_deg;
      }
      loops.push_back(l);
    }
    r["loops"] = loops;
    j["methods"][m.method] = r;
  }
  return j;
}

std::vector<nlohmann::json> CandidateLines(const LoopEvaluation& e) {
  std::vector<nlohmann::json> lines;
  for (const LoopMethodResult& m : e.methods)
    for (const CandidateRecord& c : m.candidate_records) {
      const LoopCandidateReport& r = c.report;
      nlohmann::json j{{"method", m.method},
                       {"query_keyframe", c.query_keyframe},
                       {"place_keyframe", c.place_keyframe},
                       {"from_faces", r.from_faces},
                       {"from_bow", r.from_bow},
                       {"votes", r.votes},
                       {"matched_query_faces", r.matched_query_faces},
                       {"consistent_faces", r.consistent_faces},
                       {"bow_score", r.bow_score},
                       {"keypoint_matches", r.verification.keypoint_matches},
                       {"inliers", r.verification.inliers},
                       {"icp_rmse_m", r.verification.icp_rmse_m},
                       {"overlap", r.verification.overlap},
                       {"accepted", r.verification.accepted},
                       {"rejection", r.verification.rejection},
                       {"detail", r.verification.detail},
                       {"ms",
                        {{"match", r.verification.match_ms},
                         {"ransac", r.verification.ransac_ms},
                         {"icp", r.verification.icp_ms}}}};
      if (c.true_overlap) j["true_overlap"] = *c.true_overlap;
      lines.push_back(j);
    }
  return lines;
}

void WritePrecisionRecallSvg(const LoopEvaluation& e, const std::string& path) {
  SvgPlot plot(640, 480);
  plot.SetTitle("Loop closure: precision and recall");
  plot.SetSubtitle(e.sequence + (e.has_truth ? "" : " (no ground truth: nothing to score)"));
  plot.SetXLabel("recall");
  plot.SetYLabel("precision");
  plot.SetIncludeZeroY(true);
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c"};
  std::size_t k = 0;
  for (const LoopMethodResult& m : e.methods) {
    SvgStyle style;
    style.color = colours[k++ % 3];
    std::vector<Eigen::Vector2d> points;
    for (const PrecisionRecallPoint& p : m.curve) points.emplace_back(p.recall, p.precision);
    if (points.empty()) points.emplace_back(0.0, 1.0);
    plot.AddLine(points, style, m.method);
    plot.AddMarker(Eigen::Vector2d(m.recall, m.precision), 5.0, style,
                   m.method + " operating point");
  }
  plot.AddMarker(Eigen::Vector2d(1.0, 1.0), 0.5, SvgStyle{"#ffffff", 0.1, 0.0, false}, "");
  plot.Write(path);
}

}  // namespace cairn::evaluation
