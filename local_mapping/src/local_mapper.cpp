#include "cairn/local_mapping/local_mapper.h"

#include <algorithm>
#include <utility>

#include "cairn/graph/error.h"

namespace cairn {

LocalMapper::LocalMapper(VisualOdometry& odometry, const LocalMapperOptions& options)
    : odometry_(odometry), options_(options), optimizer_(options.optimizer) {
  if (!odometry_.Keyframes().empty())
    throw InputError("LocalMapper: the odometry has processed frames already");
}

void LocalMapper::AddKeyframeConstraints(const OdometryKeyframe& keyframe) {
  optimizer_.AddVertex(keyframe.id, keyframe.T_world_camera);
  if (keyframe.id == 0) optimizer_.SetFixed(keyframe.id);
  if (keyframe.constraint_from_previous)
    optimizer_.AddConstraint(*keyframe.constraint_from_previous);
  for (const Constraint3& c : keyframe.covisibility_constraints) optimizer_.AddConstraint(c);
  report_.covisibility_constraints += keyframe.covisibility_constraints.size();
}

void LocalMapper::FollowOptimizedKeyframes(std::size_t newest) {
  const std::size_t n = odometry_.Keyframes().size();
  std::vector<std::pair<int, Pose3>> poses;
  for (std::size_t id = n > newest ? n - newest : 0; id < n; ++id)
    poses.emplace_back(static_cast<int>(id), optimizer_.Pose(static_cast<VertexId>(id)));
  odometry_.SetKeyframePoses(poses);
}

OdometryFrameResult LocalMapper::Process(const Frame& frame) {
  OdometryFrameResult result = odometry_.Process(frame);
  if (result.is_keyframe) {
    AddKeyframeConstraints(odometry_.Keyframes().back());
    if (result.keyframe_id > 0) {
      const UpdateSummary update = optimizer_.Update(UpdateMode::kLocal);
      ++report_.updates;
      report_.seconds += update.seconds;
      if (update.usable)
        FollowOptimizedKeyframes(
            std::max(options_.keyframes_followed, options_.optimizer.local_max_vertices));
      else
        ++report_.unusable_updates;
    }
  }
  const Pose3& T_world_keyframe =
      odometry_.Keyframes()[static_cast<std::size_t>(result.keyframe_id)].T_world_camera;
  const Pose3 T_keyframe_camera =
      result.is_keyframe ? Pose3::Identity() : T_world_keyframe.inverse() * result.T_world_camera;
  // A keyframe's pose moved with the window; a later frame's was registered on the moved keyframe.
  if (result.is_keyframe) result.T_world_camera = T_world_keyframe;
  frames_.push_back({result.timestamp, result.keyframe_id, T_keyframe_camera});
  return result;
}

UpdateSummary LocalMapper::Finish() {
  const UpdateSummary update = optimizer_.Update(UpdateMode::kFull);
  report_.seconds += update.seconds;
  if (update.usable) FollowOptimizedKeyframes(odometry_.Keyframes().size());
  return update;
}

Trajectory LocalMapper::FinalTrajectory() const {
  Trajectory trajectory;
  trajectory.reserve(frames_.size());
  const std::vector<OdometryKeyframe>& keyframes = odometry_.Keyframes();
  for (const FrameOnKeyframe& f : frames_)
    trajectory.push_back(
        {f.timestamp,
         keyframes[static_cast<std::size_t>(f.keyframe_id)].T_world_camera * f.T_keyframe_camera});
  return trajectory;
}

PoseGraph3 LocalMapper::Graph() const { return optimizer_.Graph(); }

}  // namespace cairn
