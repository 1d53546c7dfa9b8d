#include <gtest/gtest.h>

#include "cairn/backend/linear_algebra_threads.h"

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

}  // namespace
}  // namespace cairn
