#include "block_cholesky.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace cairn::internal {
namespace {

template <int N>
using Block = Eigen::Map<Eigen::Matrix<double, N, N>>;
template <int N>
using ConstBlock = Eigen::Map<const Eigen::Matrix<double, N, N>>;
template <int N>
using Vector = Eigen::Map<Eigen::Matrix<double, N, 1>>;

// Lower triangular L with L L^T = A (lower triangle of A read); false unless A is positive
// definite (a pivot <= 0 or not finite).
template <int N>
bool DenseCholesky(const Eigen::Matrix<double, N, N>& A, Block<N> L) {
  L.setZero();
  for (int c = 0; c < N; ++c) {
    double pivot = A(c, c);
    for (int q = 0; q < c; ++q) pivot -= L(c, q) * L(c, q);
    if (!(pivot > 0.0)) return false;
    const double l_cc = std::sqrt(pivot);
    L(c, c) = l_cc;
    for (int r = c + 1; r < N; ++r) {
      double v = A(r, c);
      for (int q = 0; q < c; ++q) v -= L(r, q) * L(c, q);
      L(r, c) = v / l_cc;
    }
  }
  return true;
}

}  // namespace

template <int N>
BlockCholesky<N>::BlockCholesky(int num_blocks, const std::vector<int>& colptr,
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
  l_values_.assign(N * N * static_cast<std::size_t>(l_ptr_[m]), 0.0);
  l_diagonal_.assign(N * N * static_cast<std::size_t>(m), 0.0);
  work_.assign(N * N * static_cast<std::size_t>(m), 0.0);
}

template <int N>
bool BlockCholesky<N>::Factorize(const double* diagonal, const double* upper) {
  const int m = num_blocks_;
  std::copy(l_ptr_.begin(), l_ptr_.end() - 1, l_fill_.begin());
  for (int k = 0; k < m; ++k) {
    // X_i = H_ki = H_ik^T for the pattern entries of column k (the rest of row k's pattern is
    // fill, where X_i starts at 0).
    for (int p = colptr_[k]; p < colptr_[k + 1]; ++p)
      Block<N>{&work_[N * N * rows_[p]]} =
          ConstBlock<N>(upper + N * N * static_cast<std::size_t>(p)).transpose();
    Eigen::Matrix<double, N, N> D = ConstBlock<N>(diagonal + N * N * static_cast<std::size_t>(k));
    for (int q = row_ptr_[k]; q < row_ptr_[k + 1]; ++q) {
      const int i = row_cols_[q];
      Block<N> X(&work_[N * N * i]);
      // L_ki L_ii^T = X_i.
      const Eigen::Matrix<double, N, N> L_ki = ConstBlock<N>(&l_diagonal_[N * N * i])
                                                   .template triangularView<Eigen::Lower>()
                                                   .solve(X.transpose())
                                                   .transpose();
      X.setZero();
      // X_j -= L_ki L_ji^T for the blocks of column i computed so far (rows i < j < k).
      for (int p = l_ptr_[i]; p < l_fill_[i]; ++p)
        Block<N>(&work_[N * N * l_rows_[p]]).noalias() -=
            L_ki * ConstBlock<N>(&l_values_[N * N * static_cast<std::size_t>(p)]).transpose();
      D.noalias() -= L_ki * L_ki.transpose();
      const int slot = l_fill_[i]++;
      l_rows_[slot] = k;
      Block<N>{&l_values_[N * N * static_cast<std::size_t>(slot)]} = L_ki;
    }
    if (!DenseCholesky<N>(D, Block<N>(&l_diagonal_[N * N * k]))) {
      // Leave the accumulators clean for the next attempt.
      for (int q = row_ptr_[k]; q < row_ptr_[k + 1]; ++q)
        Block<N>{&work_[N * N * row_cols_[q]]}.setZero();
      return false;
    }
  }
  return true;
}

template <int N>
void BlockCholesky<N>::Solve(double* b) const {
  const int m = num_blocks_;
  // L y = b, by columns.
  for (int i = 0; i < m; ++i) {
    Vector<N> y(b + N * i);
    y = ConstBlock<N>(&l_diagonal_[N * N * i]).template triangularView<Eigen::Lower>().solve(y);
    for (int p = l_ptr_[i]; p < l_ptr_[i + 1]; ++p)
      Vector<N>(b + N * l_rows_[p]).noalias() -=
          ConstBlock<N>(&l_values_[N * N * static_cast<std::size_t>(p)]) * y;
  }
  // L^T x = y, backwards.
  for (int i = m - 1; i >= 0; --i) {
    Eigen::Matrix<double, N, 1> t = Vector<N>(b + N * i);
    for (int p = l_ptr_[i]; p < l_ptr_[i + 1]; ++p)
      t.noalias() -= ConstBlock<N>(&l_values_[N * N * static_cast<std::size_t>(p)]).transpose() *
                     Vector<N>(b + N * l_rows_[p]);
    Vector<N>(b + N * i) = ConstBlock<N>(&l_diagonal_[N * N * i])
                               .transpose()
                               .template triangularView<Eigen::Upper>()
                               .solve(t);
  }
}

template class BlockCholesky<1>;
template class BlockCholesky<2>;
template class BlockCholesky<3>;

}  // namespace cairn::internal
