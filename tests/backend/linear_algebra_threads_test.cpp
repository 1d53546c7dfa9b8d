#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "cairn/backend/linear_algebra_threads.h"

// BLAS' matrix product (Fortran interface), C = alpha op(A) op(B) + beta C, column-major.
extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n,
                       const int* k, const double* alpha, const double* a, const int* lda,
                       const double* b, const int* ldb, const double* beta, double* c,
                       const int* ldc);

namespace cairn {
namespace {

TEST(LinearAlgebraThreadsTest, OneThreadSwitchesParallelRegionsOffAndRestoresTheCallersSettings) {
  SetLinearAlgebraThreads(2);
  const LinearAlgebraThreadState before = CurrentLinearAlgebraThreads();
  EXPECT_EQ(before.openmp_max_active_levels, 1);
  EXPECT_EQ(before.openblas_threads, 2);
  {
    const ScopedLinearAlgebraThreads scoped(1);
    const LinearAlgebraThreadState inside = CurrentLinearAlgebraThreads();
    EXPECT_EQ(inside.openmp_max_active_levels, 0);
    EXPECT_EQ(inside.openmp_threads, 1);
    EXPECT_EQ(inside.openblas_threads, 1);
  }
  const LinearAlgebraThreadState after = CurrentLinearAlgebraThreads();
  EXPECT_EQ(after.openmp_max_active_levels, before.openmp_max_active_levels);
  EXPECT_EQ(after.openmp_threads, before.openmp_threads);
  EXPECT_EQ(after.openblas_threads, before.openblas_threads);
}

TEST(LinearAlgebraThreadsTest, NonPositiveCountMeansOneThread) {
  const ScopedLinearAlgebraThreads scoped(0);
  EXPECT_EQ(CurrentLinearAlgebraThreads().openblas_threads, 1);
}

int ThreadsOfThisProcess() {
  int threads = 0;
  for ([[maybe_unused]] const auto& task : std::filesystem::directory_iterator("/proc/self/task"))
    ++threads;
  return threads;
}

// The largest difference between BLAS' A * B and a plain triple loop, n x n (large enough for
// OpenBLAS to split it over its threads when it has more than one).
double GemmError(int n) {
  std::vector<double> a(n * n), b(n * n), c(n * n, 0.0);
  for (int k = 0; k < n * n; ++k) {
    a[k] = std::sin(0.1 * k);
    b[k] = std::cos(0.07 * k);
  }
  const double one = 1.0, zero = 0.0;
  dgemm_("N", "N", &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, c.data(), &n);
  double error = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double expected = 0.0;
      for (int k = 0; k < n; ++k) expected += a[i + k * n] * b[k + j * n];
      error = std::max(error, std::abs(c[i + j * n] - expected));
    }
  return error;
}

// Runs in a fresh process (a death test in the threadsafe style re-runs the test program), so the
// thread counts are OpenBLAS' alone; exits 0 when every check holds, else names the first failure.
void CheckStoppedBlasWorkers() {
  auto check = [](bool ok, const char* what) {
    if (!ok) {
      std::cerr << "failed: " << what << " (" << ThreadsOfThisProcess() << " threads)\n";
      std::exit(1);
    }
  };
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  check(sched_getaffinity(0, sizeof(cpus), &cpus) == 0, "sched_getaffinity");
  // More threads than OpenBLAS' pool (one per CPU) has: the pool starts and grows.
  const int many = CPU_COUNT(&cpus) + 2;
  StopIdleBlasThreads();
  check(ThreadsOfThisProcess() == 1, "one thread after StopIdleBlasThreads");
  check(CurrentLinearAlgebraThreads().openblas_threads == 1, "BLAS on one thread");
  for (int solve = 0; solve < 2; ++solve) {  // as the optimisers do: set one thread, restore
    const ScopedLinearAlgebraThreads one(1);
    check(GemmError(300) < 1e-9, "dgemm on one thread");
  }
  check(ThreadsOfThisProcess() == 1, "one-thread solves start no worker");
  {
    const ScopedLinearAlgebraThreads scoped(many);
    check(GemmError(300) < 1e-9, "dgemm on more threads than CPUs");
    check(ThreadsOfThisProcess() == many, "the workers start again, each once");
  }
  check(GemmError(300) < 1e-9, "dgemm back on one thread");
  StopIdleBlasThreads();
  check(ThreadsOfThisProcess() == 1, "one thread after stopping the grown pool");
  check(GemmError(300) < 1e-9, "dgemm after the second stop");
  std::exit(0);
}

TEST(LinearAlgebraThreadsTest, StoppedBlasWorkersLeaveOneThreadAndStartAgainWhenAskedFor) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(CheckStoppedBlasWorkers(), ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace cairn
