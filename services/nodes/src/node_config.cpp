#include "cairn/nodes/node_config.h"

#include <limits>

#include "config_json.h"

namespace cairn::nodes {

NodeConfig ReadNodeConfig(const std::filesystem::path& file) {
  const internal::ConfigSection top(internal::LoadConfigJson(file), file, "");
  top.RejectUnknownKeys(
      {"domain", "cyclone_config", "robot", "topic_suffix", "frontend", "backend"});
  NodeConfig config;
  // Cyclone's port mapping puts domains above 232 out of range (../shared/notes/dds.md).
  top.ReadInt("domain", config.domain, 0, 232);
  top.Read("cyclone_config", config.cyclone_config);
  top.ReadInt("robot", config.robot, 0, std::numeric_limits<RobotId>::max());
  top.Read("topic_suffix", config.topic_suffix);
  top.Section("frontend");  // type-checked here; read by the frontend node
  top.Section("backend");
  return config;
}

}  // namespace cairn::nodes
