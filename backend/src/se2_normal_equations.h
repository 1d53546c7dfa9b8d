#pragma once
// The Gauss-Newton normal equations H = J^T J, g = J^T r of a 2D pose graph, in 3 x 3 blocks over
// its free poses, factorised by CHOLMOD. The sparsity pattern (a diagonal block per free pose, one
// block per distinct pair of free poses joined by a constraint) and its symbolic analysis are built
// once; each evaluation then only adds every constraint's Jacobian products into place, and each
// Levenberg-Marquardt trial refactorises H + diag(d) into the same factor. Internal.
//
// Ordering: approximate minimum degree of the pose graph (the block structure), expanded to the 3
// scalars of each pose, which is the ordering Ceres' SPARSE_NORMAL_CHOLESKY with SuiteSparse uses.
// H is stored by its upper triangle with the poses already in that order, so CHOLMOD factorises it
// as given (natural ordering) without transposing or permuting a copy on every factorisation.
// The interface (Add, Gradient, Diagonal, SolveDamped) is in the caller's free-pose order.

#include <cstddef>
#include <string>
#include <vector>

#include <cholmod.h>

namespace cairn::internal {

class Se2NormalEquations {
 public:
  // `ends` holds, per constraint, the free-pose indices (0..num_free-1) of its two ends, -1 for a
  // fixed end. Throws InputError if CHOLMOD's analysis fails.
  Se2NormalEquations(int num_free, const std::vector<int>& ends_i, const std::vector<int>& ends_j);
  ~Se2NormalEquations();
  Se2NormalEquations(const Se2NormalEquations&) = delete;
  Se2NormalEquations& operator=(const Se2NormalEquations&) = delete;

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
  // positive definite or CHOLMOD fails; y is then unspecified.
  bool SolveDamped(const std::vector<double>& damping, std::vector<double>& y, std::string* why);

  // Whether CHOLMOD chose a supernodal factor, and its number of entries (for the report).
  bool Supernodal() const { return factor_ != nullptr && factor_->is_super != 0; }
  double FactorEntries() const { return common_.lnz; }
  double FactorFlops() const { return common_.fl; }

 private:
  // Position in values_ of entry (r, c), r <= c, of the diagonal block of free pose v (the
  // diagonal block ends each of its pose's columns).
  std::size_t DiagonalEntry(int v, int r, int c) const {
    return colptr_[3 * rank_[v] + c + 1] - (c + 1) + r;
  }

  int num_free_;
  std::vector<int> ends_i_, ends_j_;
  std::vector<int> rank_;  // per free pose: its position in the elimination order
  // Per constraint with two free ends, 3 entries: entry (r, c) of its block (earlier end in the
  // order, later end) is at values_[offdiag_[3 k + c] + r]. -1 when an end is fixed.
  std::vector<int> offdiag_;
  std::vector<int> colptr_, rows_;
  std::vector<double> values_, damped_, gradient_, rhs_;
  cholmod_common common_;
  cholmod_factor* factor_ = nullptr;
  cholmod_dense* solution_ = nullptr;
  cholmod_dense* workspace_y_ = nullptr;
  cholmod_dense* workspace_e_ = nullptr;
};

}  // namespace cairn::internal
