#include "se2_normal_equations.h"

#include <algorithm>

#include <cholmod.h>

#include "cairn/graph/error.h"

namespace cairn::internal {
namespace {

// Approximate minimum degree order of a graph given by its strict lower adjacency (column j:
// neighbours i > j, increasing): order[q] = the vertex eliminated q-th.
std::vector<int> MinimumDegreeOrder(int n, std::vector<int> colptr, std::vector<int> rows) {
  cholmod_common common;
  cholmod_start(&common);
  common.print = 0;
  cholmod_sparse A{};
  A.nrow = A.ncol = static_cast<std::size_t>(n);
  A.nzmax = rows.size();
  A.p = colptr.data();
  A.i = rows.data();
  A.stype = -1;
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_PATTERN;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  std::vector<int> order(n);
  const int ok = cholmod_amd(&A, nullptr, 0, order.data(), &common);
  const int status = common.status;
  cholmod_finish(&common);
  if (!ok)
    throw InputError("sparse Levenberg-Marquardt: CHOLMOD's ordering failed (CHOLMOD status " +
                     std::to_string(status) + ")");
  return order;
}

}  // namespace

Se2NormalEquations::Se2NormalEquations(int num_free, const std::vector<int>& ends_i,
                                       const std::vector<int>& ends_j)
    : num_free_(num_free), ends_i_(ends_i), ends_j_(ends_j) {
  const int m = num_free_;
  const std::size_t num_edges = ends_i_.size();
  gradient_.assign(3 * m, 0.0);
  rhs_.assign(3 * m, 0.0);
  diagonal_.assign(9 * m, 0.0);
  damped_diagonal_.assign(9 * m, 0.0);
  rank_.assign(m, 0);
  upper_entry_.assign(num_edges, -1);
  block_colptr_.assign(m + 1, 0);
  if (m == 0) return;

  // The pose graph of the free poses by column, lower triangle: neighbours i > j of j, sorted and
  // deduplicated (repeated constraints share a block).
  std::vector<int> start(m + 1, 0);
  for (std::size_t k = 0; k < num_edges; ++k) {
    const int a = ends_i_[k], b = ends_j_[k];
    if (a >= 0 && b >= 0) ++start[std::min(a, b) + 1];
  }
  for (int j = 0; j < m; ++j) start[j + 1] += start[j];
  std::vector<int> neighbours(start[m]), fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < num_edges; ++k) {
    const int a = ends_i_[k], b = ends_j_[k];
    if (a >= 0 && b >= 0) neighbours[fill[std::min(a, b)]++] = std::max(a, b);
  }
  std::vector<int> colptr(m + 1, 0), rows;
  rows.reserve(neighbours.size());
  for (int j = 0; j < m; ++j) {
    const auto begin = neighbours.begin() + start[j], end = neighbours.begin() + start[j + 1];
    std::sort(begin, end);
    rows.insert(rows.end(), begin, std::unique(begin, end));
    colptr[j + 1] = static_cast<int>(rows.size());
  }

  const std::vector<int> order = MinimumDegreeOrder(m, colptr, rows);
  for (int q = 0; q < m; ++q) rank_[order[q]] = q;

  // The upper block triangle in that order: block column J lists its neighbours I < J.
  for (int j = 0; j < m; ++j)
    for (int p = colptr[j]; p < colptr[j + 1]; ++p)
      ++block_colptr_[std::max(rank_[j], rank_[rows[p]]) + 1];
  for (int J = 0; J < m; ++J) block_colptr_[J + 1] += block_colptr_[J];
  block_rows_.assign(block_colptr_[m], 0);
  std::vector<int> next(block_colptr_.begin(), block_colptr_.end() - 1);
  for (int j = 0; j < m; ++j)
    for (int p = colptr[j]; p < colptr[j + 1]; ++p) {
      const int a = rank_[j], b = rank_[rows[p]];
      block_rows_[next[std::max(a, b)]++] = std::min(a, b);
    }
  for (int J = 0; J < m; ++J)
    std::sort(block_rows_.begin() + block_colptr_[J], block_rows_.begin() + block_colptr_[J + 1]);
  for (std::size_t k = 0; k < num_edges; ++k) {
    const int a = ends_i_[k], b = ends_j_[k];
    if (a < 0 || b < 0) continue;
    const int lo = std::min(rank_[a], rank_[b]), hi = std::max(rank_[a], rank_[b]);
    const auto first = block_rows_.begin() + block_colptr_[hi];
    const auto last = block_rows_.begin() + block_colptr_[hi + 1];
    upper_entry_[k] = static_cast<int>(std::lower_bound(first, last, lo) - block_rows_.begin());
  }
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
  const double* Lo = i_first ? J_i : J_j;
  const double* Hi = i_first ? J_j : J_i;
  double* B = &upper_[9 * static_cast<std::size_t>(upper_entry_[k])];
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row)
      B[3 * c + row] += Lo[row] * Hi[c] + Lo[3 + row] * Hi[3 + c] + Lo[6 + row] * Hi[6 + c];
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
