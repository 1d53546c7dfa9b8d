// ReadFrontendNodeOptions (frontend_node.h): the "frontend" section of a node configuration file.

#include <limits>
#include <string>

#include "cairn/graph/error.h"
#include "cairn/nodes/frontend_node.h"
#include "config_json.h"

namespace cairn::nodes {

FrontendNodeOptions ReadFrontendNodeOptions(const std::filesystem::path& file) {
  FrontendNodeOptions options;
  options.node = ReadNodeConfig(file);
  const internal::ConfigSection top(internal::LoadConfigJson(file), file, "");
  const internal::ConfigSection section = top.Section("frontend");
  section.RejectUnknownKeys({"name", "mode", "detection_scale", "icp_stride",
                             "keep_keyframe_clouds", "wait_for_backend_ms", "progress", "map"});
  section.Read("name", options.name);
  if (section.Has("mode")) {
    std::string mode;
    section.Read("mode", mode);
    const std::optional<OdometryMode> parsed = OdometryModeFromString(mode);
    if (!parsed)
      section.Fail("mode", "'" + mode + "' is not an odometry mode (use sift, orb or dsig)");
    // The mode's defaults (the fast mode detects at half size); the keys below override them.
    const OdometryOptions defaults = OdometryOptions::ForMode(*parsed);
    options.odometry.mode = defaults.mode;
    options.odometry.features.detection_scale = defaults.features.detection_scale;
    options.odometry.icp.translation_tolerance_m = defaults.icp.translation_tolerance_m;
    options.odometry.icp.rotation_tolerance_rad = defaults.icp.rotation_tolerance_rad;
  }
  double detection_scale = options.odometry.features.detection_scale;
  section.Read("detection_scale", detection_scale);
  if (!(detection_scale >= 0.1 && detection_scale <= 1.0))
    section.Fail("detection_scale", "must be within [0.1, 1]");
  options.odometry.features.detection_scale = detection_scale;
  section.ReadInt("icp_stride", options.odometry.icp_pixel_stride, 1, 64);
  section.Read("keep_keyframe_clouds", options.keep_keyframe_clouds);
  std::int64_t wait_ms = options.wait_for_backend.count();
  section.Read("wait_for_backend_ms", wait_ms, 0, std::numeric_limits<std::int32_t>::max());
  options.wait_for_backend = std::chrono::milliseconds(wait_ms);
  section.Read("progress", options.progress);

  const internal::ConfigSection map = section.Section("map");
  map.RejectUnknownKeys({"pixel_stride", "min_depth", "max_depth", "voxel_size"});
  map.ReadInt("pixel_stride", options.map.pixel_stride, 1, 64);
  map.Read("min_depth", options.map.min_depth);
  map.Read("max_depth", options.map.max_depth);
  map.Read("voxel_size", options.map.voxel_size);
  if (!(options.map.min_depth >= 0)) map.Fail("min_depth", "must be >= 0");
  if (!(options.map.max_depth > options.map.min_depth))
    map.Fail("max_depth", "must be greater than min_depth");
  if (!(options.map.voxel_size > 0)) map.Fail("voxel_size", "must be positive");
  return options;
}

}  // namespace cairn::nodes
