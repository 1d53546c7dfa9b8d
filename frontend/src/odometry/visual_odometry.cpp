#include "cairn/frontend/visual_odometry.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cairn/frontend/depth_time_compensation.h"
#include "cairn/graph/error.h"
#include "cairn/graph/information.h"
#include "frame_extraction.h"
#include "keyframe_rule.h"
#include "registration_steps.h"
#include "stage_clock.h"

namespace cairn {
namespace {

using internal::MillisecondsSince;
using internal::StageClock;
using Information = Eigen::Matrix<double, 6, 6>;
// Inter-frame motions in the velocity that moves a depth image to its colour image's time.
constexpr std::size_t kDepthTimeMotions = 4;

void CheckFrame(const Frame& frame) {
  const std::string name = frame.source.empty() ? "frame" : "frame " + frame.source;
  if (frame.image.empty()) throw InputError(name + ": no image");
  if (frame.depth.empty()) throw InputError(name + ": no depth image");
  if (frame.depth.type() != CV_32FC1) throw InputError(name + ": depth must be CV_32FC1 metres");
  if (frame.image.size() != frame.depth.size())
    throw InputError(name + ": image " + std::to_string(frame.image.cols) + "x" +
                     std::to_string(frame.image.rows) + " and depth " +
                     std::to_string(frame.depth.cols) + "x" + std::to_string(frame.depth.rows) +
                     " differ in size");
  if (!frame.valid.empty() && frame.valid.size() != frame.depth.size())
    throw InputError(name + ": the validity mask and the depth differ in size");
  std::string error;
  if (!frame.camera.IsValid(&error)) throw InputError(name + ": camera: " + error);
}

void CopyDegeneracy(const RegistrationResult& registration, OdometryFrameResult* out) {
  out->degenerate = registration.degenerate;
  out->degenerate_direction = registration.degenerate_direction;
  out->icp_degenerate = registration.icp_degenerate;
}

// The frame's pose came through its registration to the previous frame: the result reports it.
void ReportPreviousFrameRegistration(const RegistrationResult& to_previous,
                                     OdometryFrameResult* out) {
  out->registration = Registration::kPreviousFrame;
  out->keypoint_matches = to_previous.keypoint_matches;
  out->inliers = to_previous.inliers;
  out->used_dsig = to_previous.used_dsig();
  CopyDegeneracy(to_previous, out);
  out->refined_by_icp = to_previous.refined_by_icp;
  out->refined_by_reprojection = to_previous.refined_by_reprojection;
}

}  // namespace

struct VisualOdometry::Impl {
  using FramePtr = std::shared_ptr<ProcessedFrame>;

  OdometryOptions options;
  internal::FrameExtractor extractor{options};
  KeyframeStore keyframes{options.keyframe_store};
  std::vector<OdometryObserver*> observers;
  FramePtr keyframe;  // the last keyframe's frame (the reference of the next frames)
  // The covisibility window: the newest keyframes' frames (ids with them), the last = `keyframe`.
  std::deque<std::pair<int, FramePtr>> window;
  FramePtr previous;                                 // the previous frame
  std::optional<Pose3> T_previous_current_velocity;  // last inter-frame motion, for the fallback
  // The last inter-frame motions with the time each took (s), oldest first, at most
  // kDepthTimeMotions: the velocity that moves the depth (DepthCapturePose).
  std::deque<std::pair<Pose3, double>> recent_motions;
  // The registration to the keyframe (pose, information) of the previous frame, set when that
  // frame was registered to the keyframe and is not one itself; current_to_keyframe holds the
  // current frame's until Finish moves it over.
  std::optional<std::pair<Pose3, Information>> previous_to_keyframe, current_to_keyframe;
  int frames_since_keyframe = 0;

  explicit Impl(const OdometryOptions& o) : options(o) {}

  // Seed 000 Fig. 3: keypoints -> landmark clusters -> matching against the keyframe -> RANSAC ->
  // ICP -> pose; seed 001: a new keyframe when the matches fall below the threshold.
  OdometryFrameResult Process(const Frame& frame) {
    CheckFrame(frame);
    const auto start = StageClock::now();
    OdometryFrameResult out;
    out.timestamp = frame.timestamp;
    // 1. Keypoints on the intensity image; 2. depth keypoints and landmark clusters where needed.
    const FramePtr current = std::make_shared<ProcessedFrame>(
        extractor.DetectKeypoints(frame, DepthCapturePose(frame), &out.times));
    if (NeedsClusters()) extractor.ExtractClusters(*current, &out.times);

    if (!keyframe) {  // the first frame: the origin and the first keyframe
      current->T_world_camera = Pose3::Identity();
      out.registration = Registration::kFirst;
      AddKeyframe(current, std::nullopt, Information::Zero(), false, &out);
      Finish(current, &out, start);
      Notify(*current, nullptr, -1, nullptr, &out);
      return out;
    }

    // 3. Registration to the last keyframe (matches, RANSAC, ICP), then the clusters associated
    // again with the registered motion.
    const FramePtr reference = keyframe;
    const int reference_id = keyframes.back().id;
    RegistrationResult to_keyframe =
        options.mode == OdometryMode::kDsig
            ? Register(*reference, *current, options, &out.times)
            : internal::RegisterKeypoints(*reference, *current, options, &out.times);
    // Keypoints that cannot register the keyframe try the previous frame (the nearest view)
    // before dSig tries the keyframe.
    std::optional<RegistrationResult> to_previous;
    if (!to_keyframe.converged() && options.mode != OdometryMode::kDsig) {
      if (frames_since_keyframe > 0)
        to_previous = internal::RegisterKeypoints(*previous, *current, options, &out.times);
      if (!to_previous || !to_previous->converged())
        to_keyframe = internal::WithDsigFallback(*reference, *current, std::move(to_keyframe),
                                                 options, &out.times);
    }
    out.appearance_matched_clusters = to_keyframe.matched_clusters;
    AssociateClustersWithMotion(*reference, *current, options, &to_keyframe, &out.times);
    out.matched_clusters = to_keyframe.matched_clusters;
    out.clusters_matched = to_keyframe.matches.clusters.has_value();
    out.keypoint_matches = to_keyframe.keypoint_matches;
    out.inliers = to_keyframe.inliers;

    // 4. The pose, and 5. the keyframe rule.
    if (to_keyframe.converged())
      AcceptKeyframeRegistration(current, to_keyframe, &out);
    else
      RegisterWithoutKeyframe(current, to_keyframe, std::move(to_previous), &out);
    Finish(current, &out, start);
    Notify(*current, reference.get(), reference_id, &to_keyframe, &out);
    return out;
  }

  // The depth capture's pose in the colour capture's camera frame at the mean velocity of the
  // last kDepthTimeMotions inter-frame motions, when the depth is to be moved (offset set,
  // compensation on, a motion known). Several motions, because each pose carries the error of its
  // own depth's move and one motion would feed that error back into the next move.
  std::optional<Pose3> DepthCapturePose(const Frame& frame) const {
    if (!options.compensate_depth_time || frame.depth_time_offset_s == 0.0 ||
        !std::isfinite(frame.depth_time_offset_s) || recent_motions.empty())
      return std::nullopt;
    Pose3 motion;
    double interval_s = 0;
    for (const auto& [T_step, step_s] : recent_motions) {
      motion = motion * T_step;
      interval_s += step_s;
    }
    if (!(interval_s > 0.0)) return std::nullopt;
    return ScaleMotion(motion, interval_s, frame.depth_time_offset_s);
  }

  bool NeedsClusters() const {
    if (options.use_clusters && (options.clusters_every_frame || options.register_with_clusters))
      return true;
    return std::any_of(observers.begin(), observers.end(),
                       [](const OdometryObserver* o) { return o->WantsClusters(); });
  }

  // The frame is registered to the keyframe: its pose follows; it becomes a keyframe when the
  // keyframe rule says so.
  void AcceptKeyframeRegistration(const FramePtr& current, const RegistrationResult& to_keyframe,
                                  OdometryFrameResult* out) {
    out->registration = Registration::kKeyframe;
    out->used_dsig = to_keyframe.used_dsig();
    out->single_keypoints = to_keyframe.single_keypoints;
    if (to_keyframe.used_dsig() && options.mode != OdometryMode::kDsig)
      out->fallback_reason = "keypoints: " + to_keyframe.keypoint_message + "; registered by dSig";
    CopyDegeneracy(to_keyframe, out);
    out->refined_by_icp = to_keyframe.refined_by_icp;
    out->refined_by_reprojection = to_keyframe.refined_by_reprojection;
    current->T_world_camera = keyframe->T_world_camera * to_keyframe.T_reference_current;
    if (!internal::NeedsNewKeyframe(to_keyframe, options.keyframe_min_matches)) {
      out->keyframe_id = keyframes.back().id;
      current_to_keyframe.emplace(to_keyframe.T_reference_current, to_keyframe.information);
      return;
    }
    // A weak link: the previous frame, registered to the keyframe with more matches, and the frame
    // registered to it may make a stronger chain.
    if (options.weak_keyframe_link_via_previous && previous != keyframe && previous_to_keyframe) {
      RegistrationResult to_previous = Register(*previous, *current, options, &out->times);
      if (to_previous.converged() && to_previous.inliers > to_keyframe.inliers) {
        const auto& [T_keyframe_previous, information_keyframe_previous] = *previous_to_keyframe;
        const Pose3 T_keyframe_current = T_keyframe_previous * to_previous.T_reference_current;
        ReportPreviousFrameRegistration(to_previous, out);
        current->T_world_camera = keyframe->T_world_camera * T_keyframe_current;
        AddKeyframe(current, T_keyframe_current,
                    ComposedInformation(information_keyframe_previous,
                                        to_previous.T_reference_current, to_previous.information),
                    false, out);
        return;
      }
    }
    AddKeyframe(current, to_keyframe.T_reference_current, to_keyframe.information, false, out);
  }

  // Matching against the keyframe failed: register to the previous frame (starting from
  // `keypoints_to_previous`, the keypoints' registration to it, when Process ran it), else take the
  // constant-velocity guess with a weak information; either way the frame becomes a keyframe, its
  // constraint the chain keyframe -> previous -> current.
  void RegisterWithoutKeyframe(const FramePtr& current, const RegistrationResult& to_keyframe,
                               std::optional<RegistrationResult> keypoints_to_previous,
                               OdometryFrameResult* out) {
    const Pose3 T_keyframe_previous = keyframe->T_world_camera.inverse() * previous->T_world_camera;
    RegistrationResult to_previous;
    if (keypoints_to_previous)
      to_previous = internal::WithDsigFallback(
          *previous, *current, std::move(*keypoints_to_previous), options, &out->times);
    else if (frames_since_keyframe > 0)
      to_previous = Register(*previous, *current, options, &out->times);
    if (to_previous.converged()) {
      ReportPreviousFrameRegistration(to_previous, out);
      out->fallback_reason = "keyframe: " + to_keyframe.message;
      current->T_world_camera = previous->T_world_camera * to_previous.T_reference_current;
      // Information of the chain: the weaker link dominates (a conservative approximation).
      AddKeyframe(current, T_keyframe_previous * to_previous.T_reference_current,
                  to_previous.information * 0.5, false, out);
      return;
    }
    out->registration = Registration::kConstantVelocity;
    out->fallback_reason =
        "keyframe: " + to_keyframe.message +
        (frames_since_keyframe > 0 ? "; previous frame: " + to_previous.message : "");
    const Pose3 velocity = T_previous_current_velocity.value_or(Pose3::Identity());
    current->T_world_camera = previous->T_world_camera * velocity;
    const Pose3 T_keyframe_guess = keyframe->T_world_camera.inverse() * current->T_world_camera;
    AddKeyframe(current, T_keyframe_guess, Information::Identity() * options.fallback_information,
                true, out);
  }

  // The frame becomes a keyframe: it gets its landmark clusters, and a copy of what the next
  // modules need goes to the store with the constraint from the previous keyframe.
  void AddKeyframe(const FramePtr& current, const std::optional<Pose3>& T_keyframe_current,
                   const Information& information, bool fallback, OdometryFrameResult* out) {
    extractor.ExtractClusters(*current, &out->times);
    OdometryKeyframe kf;
    kf.id = keyframes.empty() ? 0 : keyframes.back().id + 1;
    kf.timestamp = current->frame.timestamp;
    kf.T_world_camera = current->T_world_camera;
    kf.features = current->features;
    kf.depth_features = current->depth_features;
    kf.clusters = current->clusters;
    kf.camera = current->frame.camera;
    kf.image = current->frame.image;
    kf.depth = current->frame.depth;
    if (!window.empty()) {  // the window before the predecessor (which gave the pose or failed)
      std::vector<CovisibleKeyframe> earlier;
      for (std::size_t i = 0; i + 1 < window.size(); ++i)
        earlier.push_back({window[i].first, window[i].second.get()});
      kf.covisibility_constraints = RegisterToCovisibleKeyframes(earlier, *current, kf.id, options,
                                                                 &out->covisibility, &out->times);
    }
    if (T_keyframe_current) {
      Constraint3 c;
      c.from = keyframes.back().id;
      c.to = kf.id;
      c.T_from_to = *T_keyframe_current;
      c.information = information;
      c.kind = ConstraintKind::kOdometry;
      kf.constraint_from_previous = c;
      kf.constraint_is_fallback = fallback;
    }
    out->is_keyframe = true;
    out->keyframe_id = kf.id;
    window.emplace_back(kf.id, current);
    while (static_cast<int>(window.size()) > std::max(1, options.covisibility.window_keyframes))
      window.pop_front();
    keyframes.Add(std::move(kf));
    keyframe = current;
    frames_since_keyframe = -1;  // Finish() counts this frame
  }

  void Finish(const FramePtr& current, OdometryFrameResult* out, StageClock::time_point start) {
    if (previous) {
      T_previous_current_velocity = previous->T_world_camera.inverse() * current->T_world_camera;
      recent_motions.emplace_back(*T_previous_current_velocity,
                                  current->frame.timestamp - previous->frame.timestamp);
      if (recent_motions.size() > kDepthTimeMotions) recent_motions.pop_front();
    }
    previous_to_keyframe = std::exchange(current_to_keyframe, std::nullopt);
    out->T_world_camera = current->T_world_camera;
    out->clustering = current->clustering;
    out->clusters = LandmarkCount(current->clusters);
    out->clustered = current->clustered;
    previous = current;
    ++frames_since_keyframe;
    out->times.total = MillisecondsSince(start);
  }

  void SetKeyframePoses(const std::vector<std::pair<int, Pose3>>& T_world_keyframe) {
    for (const auto& [id, pose] : T_world_keyframe)
      if (id < 0 || id >= static_cast<int>(keyframes.size()))
        throw InputError("VisualOdometry::SetKeyframePoses: no keyframe " + std::to_string(id));
    // A previous frame that is not the last keyframe moves with it (later frames start from it).
    const bool previous_follows = previous && keyframe && previous != keyframe;
    const Pose3 T_keyframe_previous =
        previous_follows ? keyframe->T_world_camera.inverse() * previous->T_world_camera : Pose3();
    for (const auto& [id, pose] : T_world_keyframe) {
      keyframes.SetPose(id, pose);
      for (auto& [window_id, frame] : window)
        if (window_id == id) frame->T_world_camera = pose;
    }
    if (previous_follows) previous->T_world_camera = keyframe->T_world_camera * T_keyframe_previous;
  }

  // The observers, after the steps; their time is the result's `evaluation`, outside `total`.
  void Notify(const ProcessedFrame& current, const ProcessedFrame* reference, int reference_id,
              const RegistrationResult* to_keyframe, OdometryFrameResult* out) const {
    if (observers.empty()) return;
    const auto start = StageClock::now();
    const OdometryStep step{current, reference, reference_id, to_keyframe, *out};
    for (OdometryObserver* o : observers) o->OnFrame(step);
    out->times.evaluation = MillisecondsSince(start);
  }
};

VisualOdometry::VisualOdometry(const OdometryOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
VisualOdometry::~VisualOdometry() = default;

OdometryFrameResult VisualOdometry::Process(const Frame& frame) { return impl_->Process(frame); }
void VisualOdometry::AddObserver(OdometryObserver* observer) {
  if (observer == nullptr) throw InputError("VisualOdometry::AddObserver: null observer");
  impl_->observers.push_back(observer);
}
void VisualOdometry::RemoveObserver(OdometryObserver* observer) {
  auto& o = impl_->observers;
  o.erase(std::remove(o.begin(), o.end(), observer), o.end());
}
void VisualOdometry::SetKeyframePoses(const std::vector<std::pair<int, Pose3>>& T_world_keyframe) {
  impl_->SetKeyframePoses(T_world_keyframe);
}
const std::vector<OdometryKeyframe>& VisualOdometry::Keyframes() const {
  return impl_->keyframes.All();
}
const KeyframeStore& VisualOdometry::keyframe_store() const { return impl_->keyframes; }
const OdometryOptions& VisualOdometry::options() const { return impl_->options; }

}  // namespace cairn
