#pragma once
// What every Cairn node is told: its DDS domain and Cyclone configuration, its robot id, and the
// names of its topics. Read from a JSON file (`cairn node ... --config FILE`), every key optional:
//
//   { "domain": 0, "cyclone_config": "", "robot": 0, "topic_suffix": "",
//     "frontend": { ... },   // FrontendNodeOptions (frontend_node.h)
//     "backend":  { ... } }  // BackendNodeOptions (backend_node.h)
//
// Unknown keys and values of the wrong type are errors naming the file and the key
// ("node.json: backend.store: must be a string").

#include <cstdint>
#include <filesystem>
#include <string>

#include "cairn/graph/constraint.h"

namespace cairn::nodes {

struct NodeConfig {
  std::uint32_t domain = 0;
  // Cyclone configuration (participant.h): XML and/or file names, comma separated; empty: the
  // loopback configuration (or CYCLONEDDS_URI when set).
  std::string cyclone_config;
  RobotId robot = 0;
  // Appended to every topic name ("rt/cairn/keyframes" + suffix): tests run beside each other on
  // one domain without seeing each other's samples. Empty in production.
  std::string topic_suffix;

  std::string Topic(const char* base) const { return base + topic_suffix; }
};

// The top-level keys of the configuration file `file` (domain, cyclone_config, robot,
// topic_suffix; the sections "frontend" and "backend" are left to their nodes' readers). Throws
// InputError naming the file and the key for an unknown key or a value of the wrong type.
NodeConfig ReadNodeConfig(const std::filesystem::path& file);

}  // namespace cairn::nodes
