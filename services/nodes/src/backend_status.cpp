#include "backend_status.h"

namespace cairn::nodes::internal {

dds::Stamp NowStamp() {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  return dds::Stamp::FromSeconds(std::chrono::duration<double>(since_epoch).count());
}

dds::Health HealthOf(bool store_failed,
                     std::optional<std::chrono::steady_clock::time_point> last_problem,
                     std::chrono::milliseconds warn_period,
                     std::chrono::steady_clock::time_point now) {
  if (store_failed) return dds::Health::kError;
  if (last_problem && now - *last_problem < warn_period) return dds::Health::kWarn;
  return dds::Health::kOk;
}

dds::NodeStatusRecord StatusRecord(const GraphServiceStatus& status, const std::string& name,
                                   dds::Health health, const std::string& last_error) {
  dds::NodeStatusRecord r;
  r.header.stamp = NowStamp();
  r.node_name = name;
  r.health = health;
  const GraphServiceCounters& c = status.counters;
  r.received = static_cast<std::uint64_t>(c.received);
  r.accepted = static_cast<std::uint64_t>(c.applied);
  r.rejected = static_cast<std::uint64_t>(c.rejected);
  r.duplicates = static_cast<std::uint64_t>(c.duplicates);
  r.gaps = static_cast<std::uint64_t>(c.gaps);
  for (const auto& [stream, sequence] : status.acknowledged)
    r.acknowledged.push_back(dds::StreamSequence{stream, sequence});
  r.last_error = last_error;
  return r;
}

dds::OptimizedPosesRecord PosesRecord(const OptimizedPoses& poses) {
  dds::OptimizedPosesRecord r;
  r.header.stamp = NowStamp();
  r.header.frame_id = dds::kWorldFrameId;
  r.graph_revision = static_cast<std::uint64_t>(poses.revision);
  r.poses.reserve(poses.poses.size());
  for (const OptimizedPose& p : poses.poses)
    r.poses.push_back(dds::KeyframePose{{p.robot, p.keyframe}, p.T_world_keyframe});
  return r;
}

}  // namespace cairn::nodes::internal
