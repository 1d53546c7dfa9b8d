#include "block_cholesky_3.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace cairn::internal {
namespace {

using Block = Eigen::Map<Eigen::Matrix3d>;
using ConstBlock = Eigen::Map<const Eigen::Matrix3d>;
using Vector = Eigen::Map<Eigen::Vector3d>;

// Lower triangular L with L L^T = A (lower triangle of A read); false unless A is positive
// definite (a pivot <= 0 or not finite).
bool Cholesky3(const Eigen::Matrix3d& A, Block L) {
  const double l00_sq = A(0, 0);
  if (!(l00_sq > 0.0)) return false;
  const double l00 = std::sqrt(l00_sq);
  const double l10 = A(1, 0) / l00, l20 = A(2, 0) / l00;
  const double l11_sq = A(1, 1) - l10 * l10;
  if (!(l11_sq > 0.0)) return false;
  const double l11 = std::sqrt(l11_sq);
  const double l21 = (A(2, 1) - l20 * l10) / l11;
  const double l22_sq = A(2, 2) - l20 * l20 - l21 * l21;
  if (!(l22_sq > 0.0)) return false;
  L << l00, 0.0, 0.0, l10, l11, 0.0, l20, l21, std::sqrt(l22_sq);
  return true;
}

}  // namespace

BlockCholesky3::BlockCholesky3(int num_blocks, const std::vector<int>& colptr,
                               const std::vector<int>& rows)
    : num_blocks_(num_blocks), colptr_(colptr), rows_(rows) {
  const int m = num_blocks_;
  // Elimination tree (Liu's algorithm with path compression over the upper pattern).
  std::vector<int> parent(m, -1), ancestor(m, -1);
  for (int k = 0; k < m; ++k)
    for (int p = colptr_[k]; p < colptr_[k + 1]; ++p)
      for (int i = rows_[p]; i != -1 && i < k;) {
        const int next = ancestor[i];
        ancestor[i] = k;
        if (next == -1) parent[i] = k;
        i = next;
      }
  // Row k of L is the set of tree paths from its pattern entries up towards k.
  std::vector<int> mark(m, -1), counts(m, 0);
  row_ptr_.assign(m + 1, 0);
  for (int k = 0; k < m; ++k) {
    mark[k] = k;
    const std::size_t begin = row_cols_.size();
    for (int p = colptr_[k]; p < colptr_[k + 1]; ++p)
      for (int i = rows_[p]; mark[i] != k; i = parent[i]) {
        row_cols_.push_back(i);
        mark[i] = k;
      }
    std::sort(row_cols_.begin() + begin, row_cols_.end());
    for (std::size_t q = begin; q < row_cols_.size(); ++q) ++counts[row_cols_[q]];
    row_ptr_[k + 1] = static_cast<int>(row_cols_.size());
  }
  l_ptr_.assign(m + 1, 0);
  for (int i = 0; i < m; ++i) l_ptr_[i + 1] = l_ptr_[i] + counts[i];
  l_rows_.assign(l_ptr_[m], 0);
  l_fill_.assign(m, 0);
  l_values_.assign(9 * static_cast<std::size_t>(l_ptr_[m]), 0.0);
  l_diagonal_.assign(9 * static_cast<std::size_t>(m), 0.0);
  work_.assign(9 * static_cast<std::size_t>(m), 0.0);
}

bool BlockCholesky3::Factorize(const double* diagonal, const double* upper) {
  const int m = num_blocks_;
  std::copy(l_ptr_.begin(), l_ptr_.end() - 1, l_fill_.begin());
  for (int k = 0; k < m; ++k) {
    // X_i = H_ki = H_ik^T for the pattern entries of column k (the rest of row k's pattern is
    // fill, where X_i starts at 0).
    for (int p = colptr_[k]; p < colptr_[k + 1]; ++p)
      Block{&work_[9 * rows_[p]]} = ConstBlock(upper + 9 * static_cast<std::size_t>(p)).transpose();
    Eigen::Matrix3d D = ConstBlock(diagonal + 9 * static_cast<std::size_t>(k));
    for (int q = row_ptr_[k]; q < row_ptr_[k + 1]; ++q) {
      const int i = row_cols_[q];
      Block X(&work_[9 * i]);
      // L_ki L_ii^T = X_i.
      const Eigen::Matrix3d L_ki = ConstBlock(&l_diagonal_[9 * i])
                                       .triangularView<Eigen::Lower>()
                                       .solve(X.transpose())
                                       .transpose();
      X.setZero();
      // X_j -= L_ki L_ji^T for the blocks of column i computed so far (rows i < j < k).
      for (int p = l_ptr_[i]; p < l_fill_[i]; ++p)
        Block(&work_[9 * l_rows_[p]]).noalias() -=
            L_ki * ConstBlock(&l_values_[9 * static_cast<std::size_t>(p)]).transpose();
      D.noalias() -= L_ki * L_ki.transpose();
      const int slot = l_fill_[i]++;
      l_rows_[slot] = k;
      Block{&l_values_[9 * static_cast<std::size_t>(slot)]} = L_ki;
    }
    if (!Cholesky3(D, Block(&l_diagonal_[9 * k]))) {
      // Leave the accumulators clean for the next attempt.
      for (int q = row_ptr_[k]; q < row_ptr_[k + 1]; ++q) Block{&work_[9 * row_cols_[q]]}.setZero();
      return false;
    }
  }
  return true;
}

void BlockCholesky3::Solve(double* b) const {
  const int m = num_blocks_;
  // L y = b, by columns.
  for (int i = 0; i < m; ++i) {
    Vector y(b + 3 * i);
    y = ConstBlock(&l_diagonal_[9 * i]).triangularView<Eigen::Lower>().solve(y);
    for (int p = l_ptr_[i]; p < l_ptr_[i + 1]; ++p)
      Vector(b + 3 * l_rows_[p]).noalias() -=
          ConstBlock(&l_values_[9 * static_cast<std::size_t>(p)]) * y;
  }
  // L^T x = y, backwards.
  for (int i = m - 1; i >= 0; --i) {
    Eigen::Vector3d t = Vector(b + 3 * i);
    for (int p = l_ptr_[i]; p < l_ptr_[i + 1]; ++p)
      t.noalias() -= ConstBlock(&l_values_[9 * static_cast<std::size_t>(p)]).transpose() *
                     Vector(b + 3 * l_rows_[p]);
    Vector(b + 3 * i) =
        ConstBlock(&l_diagonal_[9 * i]).transpose().triangularView<Eigen::Upper>().solve(t);
  }
}

}  // namespace cairn::internal
