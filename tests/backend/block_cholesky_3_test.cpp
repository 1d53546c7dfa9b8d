// The 3x3-block sparse Cholesky of the sparse Levenberg-Marquardt engine against Eigen's dense
// factorisation: same solution on random sparse SPD block matrices (with fill-in), refactorisation
// of new values into the same pattern, and refusal of matrices that are not positive definite.

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "backend/src/block_cholesky_3.h"

namespace cairn::internal {
namespace {

struct BlockMatrix {
  int m = 0;
  std::vector<int> colptr, rows;        // strict upper block pattern
  std::vector<double> diagonal, upper;  // 9 per block, column-major
  Eigen::MatrixXd dense;
};

// A random pattern (a chain plus random pairs, so the factor fills in) with values making the
// matrix diagonally dominant, hence positive definite.
BlockMatrix RandomSpd(int m, unsigned seed) {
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
  M.dense = Eigen::MatrixXd::Zero(3 * m, 3 * m);
  M.colptr.push_back(0);
  for (int J = 0; J < m; ++J) {
    auto& list = earlier[J];
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    for (int I : list) {
      M.rows.push_back(I);
      Eigen::Matrix3d B;
      for (int q = 0; q < 9; ++q) B(q % 3, q / 3) = value(rng);
      M.upper.insert(M.upper.end(), B.data(), B.data() + 9);
      M.dense.block<3, 3>(3 * I, 3 * J) = B;
      M.dense.block<3, 3>(3 * J, 3 * I) = B.transpose();
    }
    M.colptr.push_back(static_cast<int>(M.rows.size()));
  }
  for (int i = 0; i < 3 * m; ++i) M.dense(i, i) = M.dense.row(i).cwiseAbs().sum() + 1.0;
  for (int J = 0; J < m; ++J) {
    const Eigen::Matrix3d D = M.dense.block<3, 3>(3 * J, 3 * J);
    M.diagonal.insert(M.diagonal.end(), D.data(), D.data() + 9);
  }
  return M;
}

TEST(BlockCholesky3, SolvesLikeDenseCholesky) {
  for (const int m : {1, 2, 7, 60, 300}) {
    BlockMatrix M = RandomSpd(m, 10 + m);
    BlockCholesky3 cholesky(m, M.colptr, M.rows);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(3 * m);
    for (int round = 0; round < 2; ++round) {  // the second time: new values, same pattern
      ASSERT_TRUE(cholesky.Factorize(M.diagonal.data(), M.upper.data())) << m;
      Eigen::VectorXd x = b;
      cholesky.Solve(x.data());
      const Eigen::VectorXd expected = M.dense.llt().solve(b);
      EXPECT_LT((x - expected).norm(), 1e-12 * expected.norm()) << m << " round " << round;
      EXPECT_LT((M.dense * x - b).norm(), 1e-12 * b.norm() * M.dense.norm());
      for (double& v : M.upper) v *= 0.5;
      for (int J = 0; J < m; ++J)
        for (int I = 0; I < m; ++I)
          if (I != J) M.dense.block<3, 3>(3 * I, 3 * J) *= 0.5;
    }
  }
}

TEST(BlockCholesky3, RefusesMatricesThatAreNotPositiveDefinite) {
  BlockMatrix M = RandomSpd(40, 3);
  BlockCholesky3 cholesky(40, M.colptr, M.rows);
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
