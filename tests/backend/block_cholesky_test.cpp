// The block sparse Cholesky (3x3 blocks: the sparse Levenberg-Marquardt engine) against Eigen's
// dense factorisation: same solution on random sparse SPD block matrices (with fill-in),
// refactorisation of new values into the same pattern, and refusal of matrices that are not
// positive definite.

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "backend/src/block_cholesky.h"

namespace cairn::internal {
namespace {

struct BlockMatrix {
  int m = 0;
  std::vector<int> colptr, rows;        // strict upper block pattern
  std::vector<double> diagonal, upper;  // 9 per block, column-major
  Eigen::MatrixXd dense;
};

// A random pattern (a chain plus random pairs, so the factor fills in) with values making the
// matrix diagonally dominant, hence positive definite. Blocks N x N.
template <int N>
BlockMatrix RandomSpd(int m, unsigned seed) {
  using BlockN = Eigen::Matrix<double, N, N>;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, m - 1);
  std::vector<std::vector<int>> earlier(m);
  for (int j = 1; j < m; ++j) earlier[j].push_back(j - 1);
  for (int e = 0; e < 2 * m; ++e) {
    const int a = pick(rng), b = pick(rng);
    if (a != b) earlier[std::max(a, b)].push_back(std::min(a, b));
  }
  BlockMatrix M;
  M.m = m;
  M.dense = Eigen::MatrixXd::Zero(N * m, N * m);
  M.colptr.push_back(0);
  for (int J = 0; J < m; ++J) {
    auto& list = earlier[J];
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    for (int I : list) {
      M.rows.push_back(I);
      BlockN B;
      for (int q = 0; q < N * N; ++q) B(q % N, q / N) = value(rng);
      M.upper.insert(M.upper.end(), B.data(), B.data() + N * N);
      M.dense.template block<N, N>(N * I, N * J) = B;
      M.dense.template block<N, N>(N * J, N * I) = B.transpose();
    }
    M.colptr.push_back(static_cast<int>(M.rows.size()));
  }
  for (int i = 0; i < N * m; ++i) M.dense(i, i) = M.dense.row(i).cwiseAbs().sum() + 1.0;
  for (int J = 0; J < m; ++J) {
    const BlockN D = M.dense.template block<N, N>(N * J, N * J);
    M.diagonal.insert(M.diagonal.end(), D.data(), D.data() + N * N);
  }
  return M;
}

template <int N>
void ExpectSolvesLikeDenseCholesky() {
  for (const int m : {1, 2, 7, 60, 300}) {
    BlockMatrix M = RandomSpd<N>(m, 10 + m);
    BlockCholesky<N> cholesky(m, M.colptr, M.rows);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(N * m);
    for (int round = 0; round < 2; ++round) {  // the second time: new values, same pattern
      ASSERT_TRUE(cholesky.Factorize(M.diagonal.data(), M.upper.data())) << m;
      Eigen::VectorXd x = b;
      cholesky.Solve(x.data());
      const Eigen::VectorXd expected = M.dense.llt().solve(b);
      EXPECT_LT((x - expected).norm(), 1e-12 * expected.norm())
          << "N " << N << ", " << m << " blocks, round " << round;
      EXPECT_LT((M.dense * x - b).norm(), 1e-12 * b.norm() * M.dense.norm());
      for (double& v : M.upper) v *= 0.5;
      for (int J = 0; J < m; ++J)
        for (int I = 0; I < m; ++I)
          if (I != J) M.dense.template block<N, N>(N * I, N * J) *= 0.5;
    }
  }
}

TEST(BlockCholesky, SolvesLikeDenseCholesky) {
  ExpectSolvesLikeDenseCholesky<1>();
  ExpectSolvesLikeDenseCholesky<2>();
  ExpectSolvesLikeDenseCholesky<3>();
}

TEST(BlockCholesky, RefusesMatricesThatAreNotPositiveDefinite) {
  BlockMatrix M = RandomSpd<3>(40, 3);
  BlockCholesky<3> cholesky(40, M.colptr, M.rows);
  // A negative pivot in the last block (detected at the end), then a singular one in the first.
  std::vector<double> bad = M.diagonal;
  bad[9 * 39 + 8] = -1.0;
  EXPECT_FALSE(cholesky.Factorize(bad.data(), M.upper.data()));
  bad = M.diagonal;
  for (int q = 0; q < 9; ++q) bad[q] = 0.0;
  EXPECT_FALSE(cholesky.Factorize(bad.data(), M.upper.data()));
  // A failed attempt leaves nothing behind: the good matrix still factorises and solves.
  ASSERT_TRUE(cholesky.Factorize(M.diagonal.data(), M.upper.data()));
  Eigen::VectorXd x = Eigen::VectorXd::Ones(120);
  cholesky.Solve(x.data());
  EXPECT_LT((M.dense * x - Eigen::VectorXd::Ones(120)).norm(), 1e-10);
}

}  // namespace
}  // namespace cairn::internal
