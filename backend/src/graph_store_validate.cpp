// What the store refuses to hold (graph_store.h, "What the store checks"), and how records are
// named in messages.

#include <cmath>

#include "graph_store_impl.h"

namespace cairn::internal {
namespace {

// |q| may differ from 1 by this much (a normalised float quaternion is well inside it).
constexpr double kUnitQuaternionTolerance = 1e-6;

std::string PoseProblem(const Pose3& pose, const char* field) {
  if (!pose.rotation.coeffs().allFinite() || !pose.translation.allFinite()) {
    return std::string(field) + " is not finite";
  }
  const double norm = pose.rotation.coeffs().norm();
  if (std::abs(norm - 1.0) > kUnitQuaternionTolerance) {
    return std::string(field) + " has a quaternion of norm " + std::to_string(norm) +
           ", not a unit quaternion";
  }
  return {};
}

}  // namespace

std::string Describe(const KeyframeRecord& k) {
  return "keyframe (robot " + std::to_string(k.robot) + ", id " + std::to_string(k.keyframe) +
         ", sequence " + std::to_string(k.sequence) + ")";
}

std::string Describe(const ConstraintRecord& c) {
  return "constraint (producer " + std::to_string(c.producer) + ", sequence " +
         std::to_string(c.sequence) + ": robot " + std::to_string(c.from.robot) + " keyframe " +
         std::to_string(c.from.keyframe) + " -> robot " + std::to_string(c.to.robot) +
         " keyframe " + std::to_string(c.to.keyframe) + ")";
}

std::string Problem(const KeyframeRecord& keyframe, const GraphStoreOptions& options) {
  if (!std::isfinite(keyframe.stamp)) return "stamp is not finite";
  if (auto problem = PoseProblem(keyframe.T_world_keyframe, "T_world_keyframe"); !problem.empty()) {
    return problem;
  }
  if (keyframe.clusters.size() > options.max_clusters) {
    return std::to_string(keyframe.clusters.size()) + " cluster summaries exceed max_clusters (" +
           std::to_string(options.max_clusters) + ")";
  }
  for (std::size_t i = 0; i < keyframe.clusters.size(); ++i) {
    const ClusterSummary& c = keyframe.clusters[i];
    if (!c.centroid.allFinite() || !c.extent.allFinite() || (c.extent.array() < 0.0).any())
      return "cluster summary " + std::to_string(i) + " (id " + std::to_string(c.id) +
             ") is not finite or has a negative extent";
  }
  return {};
}

std::string Problem(const ConstraintRecord& constraint) {
  const auto kind = static_cast<int>(constraint.kind);
  if (kind < 0 || kind > static_cast<int>(ConstraintKind::kPrior)) {
    return "unknown constraint kind " + std::to_string(kind);
  }
  if (auto problem = PoseProblem(constraint.T_from_to, "T_from_to"); !problem.empty()) {
    return problem;
  }
  if (!constraint.information.allFinite()) return "information is not finite";
  return {};
}

std::string Problem(const OptimizedPose& pose) {
  return PoseProblem(pose.T_world_keyframe, "T_world_keyframe");
}

}  // namespace cairn::internal
