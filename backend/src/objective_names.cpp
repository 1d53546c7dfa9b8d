#include "cairn/backend/objective.h"
#include "cairn/backend/optimizer.h"

#include <cstdlib>

namespace cairn {

const char* ToString(ObjectiveKind kind) {
  switch (kind) {
    case ObjectiveKind::kDefault:
      return "default";
    case ObjectiveKind::kG2o:
      return "g2o";
    case ObjectiveKind::kSeSync:
      return "se-sync";
  }
  return "unknown";
}

std::optional<ObjectiveKind> ObjectiveKindFromString(const std::string& text) {
  if (text == "default") return ObjectiveKind::kDefault;
  if (text == "g2o") return ObjectiveKind::kG2o;
  if (text == "se-sync") return ObjectiveKind::kSeSync;
  return std::nullopt;
}

const char* ToString(OptimizationTermination termination) {
  switch (termination) {
    case OptimizationTermination::kConvergence:
      return "convergence";
    case OptimizationTermination::kNoConvergence:
      return "no_convergence";
    case OptimizationTermination::kFailure:
      return "failure";
    case OptimizationTermination::kUserSuccess:
      return "user_success";
    case OptimizationTermination::kUserFailure:
      return "user_failure";
    case OptimizationTermination::kNothingToDo:
      return "nothing_to_do";
  }
  return "failure";
}

const char* ToString(Initialization init) {
  switch (init) {
    case Initialization::kChordal:
      return "chordal";
    case Initialization::kOdometry:
      return "odometry";
    case Initialization::kNone:
      return "none";
  }
  return "unknown";
}

std::optional<Initialization> InitializationFromString(const std::string& text) {
  if (text == "chordal") return Initialization::kChordal;
  if (text == "odometry") return Initialization::kOdometry;
  if (text == "none") return Initialization::kNone;
  return std::nullopt;
}

const char* ToString(SolverEngine engine) {
  switch (engine) {
    case SolverEngine::kAuto:
      return "auto";
    case SolverEngine::kCeres:
      return "ceres";
    case SolverEngine::kSparseLm:
      return "sparse-lm";
  }
  return "unknown";
}

std::optional<SolverEngine> SolverEngineFromString(const std::string& text) {
  if (text == "auto") return SolverEngine::kAuto;
  if (text == "ceres") return SolverEngine::kCeres;
  if (text == "sparse-lm") return SolverEngine::kSparseLm;
  return std::nullopt;
}

std::optional<RobustLoss> RobustLossFromString(const std::string& text) {
  RobustLoss loss;
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  if (name == "none") {
    loss.type = RobustLoss::Type::kNone;
    return colon == std::string::npos ? std::optional<RobustLoss>(loss) : std::nullopt;
  }
  if (name == "huber") {
    loss.type = RobustLoss::Type::kHuber;
  } else if (name == "cauchy") {
    loss.type = RobustLoss::Type::kCauchy;
  } else {
    return std::nullopt;
  }
  if (colon != std::string::npos) {
    const std::string value = text.substr(colon + 1);
    char* end = nullptr;
    loss.scale = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !(loss.scale > 0.0)) return std::nullopt;
  }
  return loss;
}

std::string ToString(const RobustLoss& loss) {
  switch (loss.type) {
    case RobustLoss::Type::kNone:
      return "none";
    case RobustLoss::Type::kHuber:
      return "huber:" + std::to_string(loss.scale);
    case RobustLoss::Type::kCauchy:
      return "cauchy:" + std::to_string(loss.scale);
  }
  return "none";
}

}  // namespace cairn
