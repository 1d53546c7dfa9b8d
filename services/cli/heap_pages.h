#pragma once
// Process-wide heap settings for the batch tools. Internal to the command-line programs.

namespace cairn::cli {

// Makes the main heap keep the memory it has once touched and back it with transparent huge pages
// where the kernel allows them (THP "always" or "madvise"). A pose-graph solve allocates and frees
// the same large buffers (Jacobian, normal equations, Cholesky factor) in every iteration; with the
// allocator's defaults those come from fresh mmap'd 4 KiB pages each time, and on virtual machines
// a first-touch page fault is expensive (a third of a sphere2500 solve here). Call once, first thing
// in main, before other threads start. Does nothing when GLIBC_TUNABLES already sets malloc options,
// so a user's own tuning wins. Best effort: a refusal by the kernel leaves the defaults.
void PreferLargeHeapPages();

}  // namespace cairn::cli
