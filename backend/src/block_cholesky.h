#pragma once
// Sparse Cholesky factorisation H = L L^T of a symmetric positive definite matrix made of N x N
// blocks (N = 3: the normal equations of a 2D pose graph, one block row and column per pose; N = 2
// and 1: the chordal initialisation's rotation and translation systems), with a
// fixed sparsity pattern: the symbolic part (elimination tree, pattern of L) is computed once and
// every factorisation reuses it without allocating. Up-looking, row by row of blocks (Davis,
// "Direct Methods for Sparse Linear Systems", SIAM 2006, section 4.7), on whole 3 x 3 blocks: the
// scalar algorithm of CHOLMOD's simplicial factorisation with a ninth of its index work. Internal.
//
// The matrix is given in the elimination order already (no permutation here): by its diagonal
// blocks and by the blocks H_IJ, I < J, of its strict upper block triangle, column by column.

#include <vector>

namespace cairn::internal {

template <int N>
class BlockCholesky {
 public:
  static constexpr int kBlockSize = N;
  static constexpr int kBlockEntries = N * N;

  // The upper block pattern: block column J holds block rows rows[colptr[J] .. colptr[J + 1]),
  // all < J, increasing.
  BlockCholesky(int num_blocks, const std::vector<int>& colptr, const std::vector<int>& rows);

  // Factorises H. diagonal: N^2 doubles per block, column-major N x N (full, symmetric);
  // upper: N^2 doubles per pattern entry, H_IJ column-major (rows of I, columns of J). False if H
  // is not (numerically) positive definite.
  bool Factorize(const double* diagonal, const double* upper);
  // Solves L L^T x = b in place (N entries per block), after a successful Factorize.
  void Solve(double* b) const;

  // Blocks in L, diagonal included (for reports).
  int NumFactorBlocks() const { return static_cast<int>(l_rows_.size()) + num_blocks_; }

 private:
  int num_blocks_;
  std::vector<int> colptr_, rows_;
  // Pattern of L by block rows (strictly below the diagonal): row k has columns
  // row_cols_[row_ptr_[k] .. row_ptr_[k + 1]), increasing.
  std::vector<int> row_ptr_, row_cols_;
  // L by block columns: column i's blocks L_ji (j > i) at l_ptr_[i] .., rows in l_rows_,
  // values N^2 each (column-major) in l_values_; filled row by row, so in increasing j.
  std::vector<int> l_ptr_, l_rows_, l_fill_;
  std::vector<double> l_values_;
  std::vector<double> l_diagonal_;  // L_ii, N^2 per block (lower triangular, column-major)
  std::vector<double> work_;        // N^2 per block: row k's accumulators X_i = (H - ...)_ki
};

extern template class BlockCholesky<1>;
extern template class BlockCholesky<2>;
extern template class BlockCholesky<3>;

}  // namespace cairn::internal
