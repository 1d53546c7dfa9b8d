#include "cairn/backend/linear_algebra_threads.h"

#include <algorithm>

#include <omp.h>

// OpenBLAS' own controls (declared in its cblas.h, which Debian installs under a variant folder).
extern "C" {
void openblas_set_num_threads(int num_threads);
int openblas_get_num_threads(void);
// OpenBLAS' thread pool (driver/others/blas_server.c, not in its headers): joins the workers (its
// fork handler calls it). Weak: null with a BLAS that lacks it.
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
