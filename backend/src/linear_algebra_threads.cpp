#include "cairn/backend/linear_algebra_threads.h"

#include <algorithm>

#include <dlfcn.h>
#include <omp.h>

// OpenBLAS' own controls (declared in its cblas.h, which Debian installs under a variant folder).
extern "C" {
void openblas_set_num_threads(int num_threads);
int openblas_get_num_threads(void);
// OpenBLAS' thread pool (driver/others/blas_server.c, not in its headers): joins the workers (its
// fork handler calls it). Weak: null with a BLAS that lacks it. Not looked up with dlsym, which
// cannot see it when OpenBLAS is linked into the executable (`cairn`,
// cmake/CairnStaticSolverStack.cmake).
int blas_thread_shutdown_(void) __attribute__((weak));
}

namespace cairn {
namespace {

// OpenBLAS 0.3.21 starts its whole pool again in every openblas_set_num_threads call once the pool
// was shut down (and lazily in a threaded call); leaving the count alone when it is already set
// keeps a stopped pool stopped through one-thread solves and their restore.
void SetBlasThreads(int threads) {
  if (openblas_get_num_threads() != threads) openblas_set_num_threads(threads);
}

}  // namespace

void StopIdleBlasThreads() {
  SetBlasThreads(1);
  if (blas_thread_shutdown_ != nullptr) blas_thread_shutdown_();
}

LinearAlgebraThreadState CurrentLinearAlgebraThreads() {
  LinearAlgebraThreadState state;
  state.openmp_max_active_levels = omp_get_max_active_levels();
  state.openmp_threads = omp_get_max_threads();
  state.openblas_threads = openblas_get_num_threads();
  return state;
}

void SetLinearAlgebraThreads(int threads) {
  threads = std::max(threads, 1);
  // max-active-levels 0 makes every parallel region inactive, which overrides a num_threads clause
  // (OMP_NUM_THREADS does not).
  omp_set_max_active_levels(threads > 1 ? 1 : 0);
  omp_set_num_threads(threads);
  SetBlasThreads(threads);
}

void RestoreLinearAlgebraThreads(const LinearAlgebraThreadState& state) {
  omp_set_max_active_levels(state.openmp_max_active_levels);
  omp_set_num_threads(state.openmp_threads);
  SetBlasThreads(state.openblas_threads);
}

}  // namespace cairn

// ---- Parallel regions that run on one thread, without a team.
//
// CHOLMOD's supernodal factorisation opens an OpenMP parallel region around a few small loops of
// every supernode: about 17,000 regions per factorisation of sphere2500, most of them asking for
// one thread (an if-clause) and all of them run on one thread when parallel regions are switched
// off (SetLinearAlgebraThreads(1)). libgomp still builds a team of one for each: it allocates and
// frees the team and ends it with a futex wake-up system call, a few microseconds per region on a
// virtual machine: 49,041 futex calls in one `cairn optimize sphere2500` (strace), together with
// the page faults of services/cli/heap_pages.h about half of the solve's CPU time.
//
// GCC compiles `#pragma omp parallel` to a call of GOMP_parallel(fn, data, num_threads, flags).
// This definition, linked into the program ahead of libgomp, runs fn(data) directly on the calling
// thread when libgomp would run the region on that thread alone anyway (outside any other region,
// with one thread asked for or parallel regions switched off); every other region goes to
// libgomp's own GOMP_parallel. Inside a region run directly the thread sees what it sees in a team
// of one (thread number 0 of 1 thread; worksharing loops, barriers, single and critical work as in
// a team of one) except that omp_get_level() stays 0.
extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags) {
  if (omp_get_level() == 0 && (num_threads == 1 || omp_get_max_active_levels() == 0)) {
    fn(data);
    return;
  }
  using Parallel = void (*)(void (*)(void*), void*, unsigned, unsigned);
  static const Parallel libgomp_parallel =
      reinterpret_cast<Parallel>(dlsym(RTLD_NEXT, "GOMP_parallel"));
  if (libgomp_parallel == nullptr) {  // no OpenMP runtime below: a team of one is still correct
    fn(data);
    return;
  }
  libgomp_parallel(fn, data, num_threads, flags);
}
