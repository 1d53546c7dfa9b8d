#pragma once
// The Gauss-Newton normal equations H = J^T J, g = J^T r of a 2D pose graph, in 3 x 3 blocks over
// its free poses, and their damped solution. The sparsity pattern (a diagonal block per free pose,
// one block per distinct pair of free poses joined by a constraint), its ordering and the symbolic
// factorisation are computed once; each evaluation then only adds every constraint's Jacobian
// products into place, and each Levenberg-Marquardt trial refactorises H + diag(d) into the same
// factor (block_cholesky.h). Internal.
//
// Ordering: CHOLMOD's approximate minimum degree of the pose graph (the block structure,
// ordered_graph_pattern.h), which is the ordering Ceres' SPARSE_NORMAL_CHOLESKY with SuiteSparse
// uses. H is stored in that order; the
// interface (Add, Gradient, Diagonal, SolveDamped) is in the caller's free-pose order.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "block_cholesky.h"

namespace cairn::internal {

class Se2NormalEquations {
 public:
  // `ends_i`, `ends_j` hold, per constraint, the free-pose indices (0..num_free-1) of its two ends,
  // -1 for a fixed end. Throws InputError if CHOLMOD cannot order the graph.
  Se2NormalEquations(int num_free, const std::vector<int>& ends_i, const std::vector<int>& ends_j);

  int NumUnknowns() const { return 3 * num_free_; }

  // Starts an assembly: H = 0, g = 0.
  void SetZero();
  // Adds constraint k's terms, with r its weighted residual (3) and J_i, J_j (3 x 3, row-major)
  // the derivatives by its ends' poses (ignored at a fixed end).
  void Add(std::size_t k, const double* r, const double* J_i, const double* J_j);

  // g = J^T r, 3 entries per free pose.
  const std::vector<double>& Gradient() const { return gradient_; }
  // diag(H), 3 entries per free pose.
  void Diagonal(std::vector<double>& diagonal) const;

  // Factorises H + diag(damping) (damping: one entry per unknown) and solves
  // (H + diag(damping)) y = g. False, with the reason in *why, when the damped matrix is not
  // positive definite; y is then unspecified.
  bool SolveDamped(const std::vector<double>& damping, std::vector<double>& y, std::string* why);

  // Blocks in the Cholesky factor, diagonal included (for the report).
  int FactorBlocks() const { return cholesky_ ? cholesky_->NumFactorBlocks() : 0; }

 private:
  int num_free_;
  std::vector<int> ends_i_, ends_j_;
  std::vector<int> rank_;  // per free pose: its position in the elimination order
  // Upper block triangle in the elimination order: block column J holds the blocks H_IJ, I < J,
  // of rows block_rows_[block_colptr_[J] ..], 9 values each (column-major) in upper_.
  std::vector<int> block_colptr_, block_rows_;
  std::vector<double> upper_;
  std::vector<double> diagonal_, damped_diagonal_;  // 9 per pose, in the elimination order
  std::vector<int> upper_entry_;  // per constraint: its block in upper_, -1 if an end is fixed
  std::vector<double> gradient_, rhs_;
  std::unique_ptr<BlockCholesky<3>> cholesky_;
};

}  // namespace cairn::internal
