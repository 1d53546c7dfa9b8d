#pragma once
// A pose graph laid out for Ceres: contiguous parameter blocks, one cost function per constraint,
// owned here (the ceres::Problem built on top does not take ownership, so the same cost functions
// can serve several problems, e.g. the incremental optimiser's local windows). Internal.

#include <memory>
#include <set>
#include <unordered_map>
#include <vector>

#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include "cairn/backend/optimizer.h"
#include "pose_parameters.h"

namespace cairn::internal {

template <class PoseT>
class PoseProblemData {
 public:
  using Params = PoseParameters<PoseT>;
  using Constraint = BasicConstraint<PoseT>;

  PoseProblemData(ObjectiveKind kind, const std::array<RobustLoss, 3>& losses)
      : kind_(kind), manifold_(Params::MakeManifold()) {
    for (std::size_t k = 0; k < losses.size(); ++k) loss_by_kind_[k] = MakeLoss(losses[k]);
  }

  // Adds a vertex (its parameter block); returns false if it exists already.
  bool AddVertex(VertexId id, const PoseT& pose) {
    if (slot_.count(id)) return false;
    slot_[id] = static_cast<int>(blocks_.size());
    blocks_.push_back(std::make_unique<double[]>(Params::kSize));
    Params::Write(pose, blocks_.back().get());
    ids_.push_back(id);
    return true;
  }
  // Adds a constraint between existing vertices; returns its index.
  std::size_t AddConstraint(const Constraint& c) {
    bool repaired = false;
    costs_.push_back(MakeCostFunction(c, kind_, &repaired));
    if (repaired) ++information_repaired_;
    ends_.emplace_back(slot_.at(c.from), slot_.at(c.to));
    kinds_.push_back(c.kind);
    return costs_.size() - 1;
  }

  double* Block(VertexId id) { return blocks_[slot_.at(id)].get(); }
  const double* Block(VertexId id) const { return blocks_[slot_.at(id)].get(); }
  PoseT Pose(VertexId id) const { return Params::Read(Block(id)); }
  void SetPose(VertexId id, const PoseT& pose) { Params::Write(pose, Block(id)); }
  bool HasVertex(VertexId id) const { return slot_.count(id) != 0; }
  std::size_t NumVertices() const { return blocks_.size(); }
  std::size_t NumConstraints() const { return costs_.size(); }
  const std::vector<VertexId>& VertexIds() const { return ids_; }
  std::pair<int, int> Ends(std::size_t k) const { return ends_[k]; }
  VertexId IdOfSlot(int slot) const { return ids_[slot]; }
  std::size_t information_repaired() const { return information_repaired_; }

  // Adds the residual block of constraint k to `problem` (parameter blocks added on first use).
  void AddResidualTo(ceres::Problem& problem, std::size_t k) {
    double* a = blocks_[ends_[k].first].get();
    double* b = blocks_[ends_[k].second].get();
    for (double* p : {a, b})
      if (!problem.HasParameterBlock(p))
        problem.AddParameterBlock(p, Params::kSize, manifold_.get());
    problem.AddResidualBlock(costs_[k].get(), loss_by_kind_[static_cast<int>(kinds_[k])].get(), a,
                             b);
  }

  // Adds every constraint's residual block to `problem`, parameter blocks in order of first use (as
  // repeated AddResidualTo would, without its look-ups).
  void AddAllResidualsTo(ceres::Problem& problem) {
    std::vector<char> added(blocks_.size(), 0);
    for (std::size_t k = 0; k < costs_.size(); ++k) {
      const auto [a, b] = ends_[k];
      for (int slot : {a, b})
        if (!added[slot]) {
          problem.AddParameterBlock(blocks_[slot].get(), Params::kSize, manifold_.get());
          added[slot] = 1;
        }
      problem.AddResidualBlock(costs_[k].get(), loss_by_kind_[static_cast<int>(kinds_[k])].get(),
                               blocks_[a].get(), blocks_[b].get());
    }
  }

  // Sum of squared weighted residuals of every constraint (no robust loss, no 1/2).
  double Objective() const {
    double total = 0.0;
    std::vector<double> r(16);
    for (std::size_t k = 0; k < costs_.size(); ++k) total += SquaredResidual(k, r);
    return total;
  }
  double SquaredResidual(std::size_t k, std::vector<double>& scratch) const {
    const double* params[2] = {blocks_[ends_[k].first].get(), blocks_[ends_[k].second].get()};
    scratch.resize(costs_[k]->num_residuals());
    costs_[k]->Evaluate(params, scratch.data(), nullptr);
    double s = 0.0;
    for (double v : scratch) s += v * v;
    return s;
  }

  static ceres::Problem::Options ProblemOptions() {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }

 private:
  static std::unique_ptr<ceres::LossFunction> MakeLoss(const RobustLoss& loss) {
    // Ceres' losses take the squared scale: rho(s) with s = |r|^2 and threshold a^2.
    switch (loss.type) {
      case RobustLoss::Type::kHuber:
        return std::make_unique<ceres::HuberLoss>(loss.scale);
      case RobustLoss::Type::kCauchy:
        return std::make_unique<ceres::CauchyLoss>(loss.scale);
      case RobustLoss::Type::kNone:
        break;
    }
    return nullptr;
  }

  ObjectiveKind kind_;
  std::unique_ptr<ceres::Manifold> manifold_;
  std::array<std::unique_ptr<ceres::LossFunction>, 3> loss_by_kind_;
  std::unordered_map<VertexId, int> slot_;
  std::vector<std::unique_ptr<double[]>> blocks_;
  std::vector<VertexId> ids_;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs_;
  std::vector<std::pair<int, int>> ends_;
  std::vector<ConstraintKind> kinds_;
  std::size_t information_repaired_ = 0;
};

// Fills `data` with every vertex and constraint of `graph`.
template <class PoseT>
void LoadGraph(const BasicPoseGraph<PoseT>& graph, PoseProblemData<PoseT>& data) {
  for (const auto& [id, pose] : graph.vertices) data.AddVertex(id, pose);
  for (const auto& c : graph.constraints) data.AddConstraint(c);
}

// Throws InputError on constraints to missing vertices and on non-finite values.
template <class PoseT>
void ValidateGraph(const BasicPoseGraph<PoseT>& graph);

}  // namespace cairn::internal
