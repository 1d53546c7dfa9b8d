#include "cairn/frontend/covisibility.h"

#include <vector>

#include "cairn/frontend/processed_frame.h"
#include "cairn/frontend/registration.h"
#include "cairn/frontend/visual_odometry.h"
#include "stage_clock.h"

namespace cairn {
namespace {

bool Within(const Pose3& motion, double max_m, double max_rad) {
  return motion.translation.norm() <= max_m && motion.angle() <= max_rad;
}

}  // namespace

std::vector<Constraint3> RegisterToCovisibleKeyframes(const std::vector<CovisibleKeyframe>& window,
                                                      ProcessedFrame& keyframe, int keyframe_id,
                                                      const OdometryOptions& options,
                                                      CovisibilityReport* report,
                                                      OdometryStageTimes* times) {
  if (window.empty()) return {};
  report->ran = true;
  const auto start = internal::StageClock::now();
  const CovisibilityOptions& o = options.covisibility;
  OdometryOptions keypoints_only = options;
  keypoints_only.dsig_fallback = false;  // dSig's poses are too coarse for a constraint
  std::vector<Constraint3> constraints;
  OdometryStageTimes inner;  // the registrations' own stages, not the frame's
  for (const CovisibleKeyframe& reference : window) {
    const Pose3 estimate = reference.frame->T_world_camera.inverse() * keyframe.T_world_camera;
    if (!Within(estimate, o.max_distance_m, o.max_angle_rad)) continue;
    ++report->candidates;
    const RegistrationResult r = Register(*reference.frame, keyframe, keypoints_only, &inner);
    if (!r.converged() || r.inliers < o.min_inliers) {
      ++report->failed;
      continue;
    }
    if (!Within(estimate.inverse() * r.T_reference_current, o.max_disagreement_m,
                o.max_disagreement_rad)) {
      ++report->disagreed;
      continue;
    }
    Constraint3 c;
    c.from = reference.id;
    c.to = keyframe_id;
    c.T_from_to = r.T_reference_current;
    c.information = r.information;
    c.kind = ConstraintKind::kOdometry;
    constraints.push_back(c);
    ++report->accepted;
  }
  times->covisibility += internal::MillisecondsSince(start);
  return constraints;
}

}  // namespace cairn
