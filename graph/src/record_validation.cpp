#include "cairn/graph/record_validation.h"

#include <cmath>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "cairn/graph/information.h"

namespace cairn {
namespace {

const char* const kAxes[] = {"x", "y", "z"};

// The first non-finite component of a 3-vector, as FIELD.x / FIELD.y / FIELD.z.
std::optional<RecordProblem> FiniteVector(const Eigen::Vector3d& v, const std::string& field) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i])) return RecordProblem{field + "." + kAxes[i], "not finite"};
  return std::nullopt;
}

std::optional<RecordProblem> FiniteStamp(double stamp) {
  if (!std::isfinite(stamp)) return RecordProblem{"stamp", "not finite"};
  return std::nullopt;
}

std::optional<RecordProblem> ValidateInformation(const ConstraintRecord::Information& info) {
  for (int i = 0; i < 36; ++i)
    if (!std::isfinite(info(i / 6, i % 6)))
      return RecordProblem{"information[" + std::to_string(i) + "]", "not finite"};
  if (IsPositiveSemiDefinite<6>(info, kInformationTolerance)) return std::nullopt;
  const double scale = info.cwiseAbs().maxCoeff();
  for (int row = 0; row < 6; ++row) {
    for (int col = row + 1; col < 6; ++col) {
      if (std::abs(info(row, col) - info(col, row)) > kInformationTolerance * scale) {
        std::ostringstream problem;
        problem << "not symmetric: element (" << row << "," << col << ") = " << info(row, col)
                << " but (" << col << "," << row << ") = " << info(col, row);
        return RecordProblem{"information", problem.str()};
      }
    }
  }
  const Eigen::SelfAdjointEigenSolver<ConstraintRecord::Information> eigen(
      0.5 * (info + info.transpose()), Eigen::EigenvaluesOnly);
  std::ostringstream problem;
  problem << "not positive semi-definite (smallest eigenvalue " << eigen.eigenvalues().minCoeff()
          << ")";
  return RecordProblem{"information", problem.str()};
}

}  // namespace

std::optional<RecordProblem> ValidatePose(const Pose3& pose, const std::string& field) {
  if (auto problem = FiniteVector(pose.translation, field + ".translation")) return problem;
  const Eigen::Quaterniond& q = pose.rotation;
  const double coefficients[] = {q.w(), q.x(), q.y(), q.z()};
  const char* const names[] = {"w", "x", "y", "z"};
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(coefficients[i]))
      return RecordProblem{field + ".rotation." + names[i], "not finite"};
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kUnitQuaternionTolerance)) {
    std::ostringstream problem;
    problem << "not a unit quaternion (norm " << norm << ", tolerance " << kUnitQuaternionTolerance
            << ")";
    return RecordProblem{field + ".rotation", problem.str()};
  }
  return std::nullopt;
}

std::optional<RecordProblem> Validate(const KeyframeRecord& keyframe, std::size_t max_clusters) {
  if (auto problem = FiniteStamp(keyframe.stamp)) return problem;
  if (auto problem = ValidatePose(keyframe.T_world_keyframe, "T_world_keyframe")) return problem;
  if (keyframe.clusters.size() > max_clusters)
    return RecordProblem{"clusters", std::to_string(keyframe.clusters.size()) +
                                         " cluster summaries exceed max_clusters (" +
                                         std::to_string(max_clusters) + ")"};
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < keyframe.clusters.size(); ++i) {
    const ClusterSummary& c = keyframe.clusters[i];
    const std::string field = "clusters[" + std::to_string(i) + "]";
    if (!ids.insert(c.id).second)
      return RecordProblem{field + ".id", "duplicate cluster id " + std::to_string(c.id)};
    if (auto problem = FiniteVector(c.centroid, field + ".centroid")) return problem;
    if (auto problem = FiniteVector(c.extent, field + ".extent")) return problem;
    if ((c.extent.array() < 0.0).any()) return RecordProblem{field + ".extent", "negative extent"};
  }
  return std::nullopt;
}

std::optional<RecordProblem> Validate(const ConstraintRecord& constraint) {
  const auto kind = static_cast<int>(constraint.kind);
  if (kind < 0 || kind > static_cast<int>(ConstraintKind::kPrior))
    return RecordProblem{"kind", "unknown constraint kind " + std::to_string(kind)};
  const bool one_keyframe = constraint.from == constraint.to;
  if (constraint.kind == ConstraintKind::kPrior && !one_keyframe)
    return RecordProblem{"to", "a prior must name the same keyframe at both ends"};
  if (constraint.kind != ConstraintKind::kPrior && one_keyframe)
    return RecordProblem{"to",
                         std::string(constraint.kind == ConstraintKind::kOdometry ? "an " : "a ") +
                             ToString(constraint.kind) + " constraint joins robot " +
                             std::to_string(constraint.from.robot) + " keyframe " +
                             std::to_string(constraint.from.keyframe) + " to itself"};
  if (auto problem = FiniteStamp(constraint.stamp)) return problem;
  if (auto problem = ValidatePose(constraint.T_from_to, "T_from_to")) return problem;
  return ValidateInformation(constraint.information);
}

std::optional<RecordProblem> Validate(const OptimizedPose& pose) {
  return ValidatePose(pose.T_world_keyframe, "T_world_keyframe");
}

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

}  // namespace cairn
