#include <algorithm>
#include <atomic>

#include <gtest/gtest.h>
#include <omp.h>

#include "cairn/backend/linear_algebra_threads.h"

// What GCC emits for `#pragma omp parallel num_threads(n)` (n = 0: no clause); the backend's
// definition is the one linked.
extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags);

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

// A parallel region's body: counts the threads that ran it and records what they saw.
struct RegionRecord {
  std::atomic<int> runs{0};
  std::atomic<int> max_team{0};
  std::atomic<int> level{-1};
};
void RecordRegion(void* data) {
  auto* record = static_cast<RegionRecord*>(data);
  ++record->runs;
  record->max_team = std::max(record->max_team.load(), omp_get_num_threads());
  record->level = omp_get_level();
}

TEST(LinearAlgebraThreadsTest, SingleThreadRegionsRunDirectlyOthersGetATeam) {
  {
    const ScopedLinearAlgebraThreads scoped(1);
    for (unsigned requested : {0u, 1u, 4u}) {  // switched off: every region is serial
      RegionRecord r;
      GOMP_parallel(&RecordRegion, &r, requested, 0);
      EXPECT_EQ(r.runs, 1) << requested;
      EXPECT_EQ(r.max_team, 1) << requested;
      EXPECT_EQ(r.level, 0) << requested;  // run directly, not in a team of one
    }
  }
  const ScopedLinearAlgebraThreads scoped(2);
  RegionRecord one;
  GOMP_parallel(&RecordRegion, &one, 1, 0);
  EXPECT_EQ(one.runs, 1);
  EXPECT_EQ(one.level, 0);
  RegionRecord two;
  GOMP_parallel(&RecordRegion, &two, 2, 0);  // libgomp's team
  EXPECT_EQ(two.runs, 2);
  EXPECT_EQ(two.max_team, 2);
  EXPECT_EQ(two.level, 1);
}

}  // namespace
}  // namespace cairn
