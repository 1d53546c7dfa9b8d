#pragma once
// Process-wide heap settings for Cairn's programs (cairn, cairn-sensor); executables only, never a
// library. Why and what it gains: docs/process_tuning.md.

namespace cairn::cli {

// Makes the heap keep the memory it has once touched and backs the main heap with transparent huge
// pages where the kernel allows them (THP "always" or "madvise"). A pose-graph solve allocates and
// frees the same large buffers (Jacobian, normal equations, Cholesky factor) in every iteration,
// and OpenCV's SIFT some 60 MB of pyramid images per 640x480 frame; with the allocator's defaults
// those come from fresh mmap'd 4 KiB pages each time, and on virtual machines a first-touch page
// fault is expensive. Costs resident memory that is not given back (up to the largest working
// set, at most 1 GiB of reserve). Call once, first thing in main, before other threads start. Does
// nothing when GLIBC_TUNABLES already sets malloc options, so a user's own tuning wins. Best
// effort: a refusal by the kernel leaves the defaults.
void PreferLargeHeapPages();

}  // namespace cairn::cli
