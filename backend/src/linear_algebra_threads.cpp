#include "cairn/backend/linear_algebra_threads.h"

#include <algorithm>

#include <omp.h>

// OpenBLAS' own controls (declared in its cblas.h, which Debian installs under a variant folder).
extern "C" {
void openblas_set_num_threads(int num_threads);
int openblas_get_num_threads(void);
}

namespace cairn {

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
  openblas_set_num_threads(threads);
}

void RestoreLinearAlgebraThreads(const LinearAlgebraThreadState& state) {
  omp_set_max_active_levels(state.openmp_max_active_levels);
  omp_set_num_threads(state.openmp_threads);
  openblas_set_num_threads(state.openblas_threads);
}

}  // namespace cairn
