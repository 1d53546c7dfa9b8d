#include "se2_normal_equations.h"

#include <algorithm>

#include "ordered_graph_pattern.h"

namespace cairn::internal {

Se2NormalEquations::Se2NormalEquations(int num_free, const std::vector<int>& ends_i,
                                       const std::vector<int>& ends_j)
    : num_free_(num_free), ends_i_(ends_i), ends_j_(ends_j) {
  const int m = num_free_;
  gradient_.assign(3 * m, 0.0);
  rhs_.assign(3 * m, 0.0);
  diagonal_.assign(9 * m, 0.0);
  damped_diagonal_.assign(9 * m, 0.0);
  OrderedGraphPattern pattern = OrderGraphPattern(m, ends_i_, ends_j_);
  rank_ = std::move(pattern.rank);
  block_colptr_ = std::move(pattern.colptr);
  block_rows_ = std::move(pattern.rows);
  upper_entry_ = std::move(pattern.edge_entry);
  upper_.assign(9 * block_rows_.size(), 0.0);
  cholesky_ = std::make_unique<BlockCholesky<3>>(m, block_colptr_, block_rows_);
}

void Se2NormalEquations::SetZero() {
  std::fill(upper_.begin(), upper_.end(), 0.0);
  std::fill(diagonal_.begin(), diagonal_.end(), 0.0);
  std::fill(gradient_.begin(), gradient_.end(), 0.0);
}

void Se2NormalEquations::Add(std::size_t k, const double* r, const double* J_i, const double* J_j) {
  const int ends[2] = {ends_i_[k], ends_j_[k]};
  const double* J[2] = {J_i, J_j};
  // Row-major: J[e][3 * row + column]; blocks are column-major.
  for (int e = 0; e < 2; ++e) {
    const int v = ends[e];
    if (v < 0) continue;
    const double* A = J[e];
    double* D = &diagonal_[9 * rank_[v]];
    for (int c = 0; c < 3; ++c) {
      gradient_[3 * v + c] += A[c] * r[0] + A[3 + c] * r[1] + A[6 + c] * r[2];
      for (int row = 0; row < 3; ++row)
        D[3 * c + row] += A[row] * A[c] + A[3 + row] * A[3 + c] + A[6 + row] * A[6 + c];
    }
  }
  if (upper_entry_[k] < 0) return;
  // Block (earlier end in the order, later end) = J_earlier^T J_later.
  const bool i_first = rank_[ends[0]] < rank_[ends[1]];
  const double* J_lo = i_first ? J_i : J_j;
  const double* J_hi = i_first ? J_j : J_i;
  double* B = &upper_[9 * static_cast<std::size_t>(upper_entry_[k])];
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row)
      B[3 * c + row] +=
          J_lo[row] * J_hi[c] + J_lo[3 + row] * J_hi[3 + c] + J_lo[6 + row] * J_hi[6 + c];
}

void Se2NormalEquations::Diagonal(std::vector<double>& diagonal) const {
  diagonal.resize(3 * num_free_);
  for (int v = 0; v < num_free_; ++v)
    for (int c = 0; c < 3; ++c) diagonal[3 * v + c] = diagonal_[9 * rank_[v] + 4 * c];
}

bool Se2NormalEquations::SolveDamped(const std::vector<double>& damping, std::vector<double>& y,
                                     std::string* why) {
  const int n = NumUnknowns();
  y.resize(n);
  if (n == 0) return true;
  std::copy(diagonal_.begin(), diagonal_.end(), damped_diagonal_.begin());
  for (int v = 0; v < num_free_; ++v)
    for (int c = 0; c < 3; ++c) damped_diagonal_[9 * rank_[v] + 4 * c] += damping[3 * v + c];
  if (!cholesky_->Factorize(damped_diagonal_.data(), upper_.data())) {
    if (why) *why = "the damped normal equations are not positive definite";
    return false;
  }
  for (int v = 0; v < num_free_; ++v)
    for (int c = 0; c < 3; ++c) rhs_[3 * rank_[v] + c] = gradient_[3 * v + c];
  cholesky_->Solve(rhs_.data());
  for (int v = 0; v < num_free_; ++v)
    for (int c = 0; c < 3; ++c) y[3 * v + c] = rhs_[3 * rank_[v] + c];
  return true;
}

}  // namespace cairn::internal
