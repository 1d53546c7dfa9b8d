#pragma once
// Thread control of the dense kernels under the sparse Cholesky factorisations (CHOLMOD's
// supernodal factorisation calls BLAS and runs a few OpenMP loops).
//
// Debian's CHOLMOD asks OpenMP for four threads in its supernodal loops whatever OMP_NUM_THREADS
// says, and OpenBLAS starts one thread per core. On a small machine these threads mostly wait on
// each other (futex calls) instead of factorising. Cairn therefore runs the linear algebra on the
// optimiser's `num_threads`; with one thread, OpenMP's nested parallel regions are switched off
// (max-active-levels 0) and OpenBLAS runs single-threaded.
//
// The settings are process-wide (they belong to OpenMP and OpenBLAS, not to Cairn). The scoped form
// restores the caller's settings on exit, so a program with its own OpenMP work is left as it was.

namespace cairn {

/// The process-wide thread settings of OpenMP (max active levels) and OpenBLAS.
struct LinearAlgebraThreadState {
  int openmp_max_active_levels = 0;
  int openmp_threads = 1;
  int openblas_threads = 1;
};

LinearAlgebraThreadState CurrentLinearAlgebraThreads();
/// Runs CHOLMOD and BLAS on `threads` threads (>= 1).
void SetLinearAlgebraThreads(int threads);
void RestoreLinearAlgebraThreads(const LinearAlgebraThreadState& state);

/// Runs BLAS on one thread (the optimisers' default) and stops OpenBLAS' worker threads. OpenBLAS
/// (its pthread build) starts a worker per core as it loads, and each worker spins in sched_yield
/// for OpenBLAS' thread timeout (about 0.1 s) before it sleeps, although Cairn runs BLAS on one
/// thread unless asked for more: in a short `cairn optimize` the spinning worker takes as much CPU
/// as the whole solve. One-thread solves keep the pool stopped;
/// SetLinearAlgebraThreads(n > 1) starts it again. Does nothing more with a BLAS that has no such
/// pool. Call first thing in main (cairn and cairn-sensor do), not while another thread runs BLAS.
void StopIdleBlasThreads();

/// Sets the thread count for its lifetime and restores the previous settings afterwards.
class ScopedLinearAlgebraThreads {
 public:
  explicit ScopedLinearAlgebraThreads(int threads) : saved_(CurrentLinearAlgebraThreads()) {
    SetLinearAlgebraThreads(threads);
  }
  ~ScopedLinearAlgebraThreads() { RestoreLinearAlgebraThreads(saved_); }
  ScopedLinearAlgebraThreads(const ScopedLinearAlgebraThreads&) = delete;
  ScopedLinearAlgebraThreads& operator=(const ScopedLinearAlgebraThreads&) = delete;

 private:
  LinearAlgebraThreadState saved_;
};

}  // namespace cairn
