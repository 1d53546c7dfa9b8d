#pragma once
// What makes a graph record (keyframe_records.h) valid: one check per record type, shared by every
// module that receives, stores or applies records (the DDS conversion in services/dds, the graph
// store and the graph service in store/). Each of them adds only rules of its own: the wire
// format's fields (services/dds), the service's graph rules (known ends, no priors, non-zero
// information; store/graph_service.h).

#include <cstddef>
#include <limits>
#include <optional>
#include <string>

#include "cairn/graph/keyframe_records.h"
#include "cairn/graph/pose.h"

namespace cairn {

inline constexpr double kUnitQuaternionTolerance = 1e-6;  // allowed | |q| - 1 | of a rotation
inline constexpr double kInformationTolerance = 1e-9;     // relative, as IsPositiveSemiDefinite's

// Why a record is invalid: the first offending field and what is wrong with it.
struct RecordProblem {
  // The field in the record's spelling: "stamp", "T_world_keyframe.translation.x",
  // "T_from_to.rotation", "information[7]" (row-major index, row * 6 + column), "information",
  // "clusters[2].extent", "to".
  std::string field;
  std::string problem;  // e.g. "not finite", "not a unit quaternion (norm 1.1, tolerance 1e-06)"
  std::string ToString() const { return field + ": " + problem; }
};

// A pose: finite components, and a quaternion of unit norm within kUnitQuaternionTolerance.
// `field` names the pose; the problem names its part (FIELD.translation.x, FIELD.rotation.w,
// FIELD.rotation).
std::optional<RecordProblem> ValidatePose(const Pose3& pose, const std::string& field);

// A keyframe: finite stamp, a valid T_world_keyframe, at most `max_clusters` cluster summaries
// with ids unique within the keyframe, finite centroids and finite extents >= 0.
std::optional<RecordProblem> Validate(
    const KeyframeRecord& keyframe,
    std::size_t max_clusters = std::numeric_limits<std::size_t>::max());

// A constraint: a known kind; a prior names one keyframe at both ends, an odometry or loop
// constraint two different keyframes; finite stamp; a valid T_from_to; information finite,
// symmetric within kInformationTolerance relative to its largest entry and positive
// semi-definite (smallest eigenvalue >= -kInformationTolerance * largest |eigenvalue|). Zero
// information is valid.
std::optional<RecordProblem> Validate(const ConstraintRecord& constraint);

// An optimised pose: a valid T_world_keyframe.
std::optional<RecordProblem> Validate(const OptimizedPose& pose);

// Names a record in messages: "keyframe (robot 2, id 7, sequence 5)", "constraint (producer 1,
// sequence 9: robot 1 keyframe 3 -> robot 1 keyframe 4)".
std::string Describe(const KeyframeRecord& keyframe);
std::string Describe(const ConstraintRecord& constraint);

}  // namespace cairn
