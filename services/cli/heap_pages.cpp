#include "cli/heap_pages.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace cairn::cli {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
// Virtual address space reserved for the heap in one brk step; only pages touched cost memory.
constexpr std::size_t kHeapReserve = std::size_t{1} << 30;
// glibc's largest mmap threshold on 64-bit (larger values are refused): blocks below it come
// from the heap, so the huge-page heap serves them and freeing them does not unmap them.
constexpr std::size_t kMmapThreshold = std::size_t{32} << 20;
// glibc's default top pad (mallopt(3)), restored once the reserve is in place.
constexpr std::size_t kDefaultTopPad = std::size_t{128} << 10;

bool UserTunesMalloc() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  return tunables != nullptr && std::strstr(tunables, "glibc.malloc.") != nullptr;
}

}  // namespace

void PreferLargeHeapPages() {
  if (UserTunesMalloc()) return;
  // Keep freed memory instead of returning it to the kernel, take large blocks from the heap.
  if (mallopt(M_TRIM_THRESHOLD, static_cast<int>(kHeapReserve)) == 0) return;
  if (mallopt(M_MMAP_THRESHOLD, static_cast<int>(kMmapThreshold)) == 0) return;
  if (mallopt(M_TOP_PAD, static_cast<int>(kHeapReserve)) == 0) return;
  // Grow the heap once by the reserve: a block larger than what is left at the top makes malloc
  // extend the heap by the block plus the top pad. Then mark the aligned part of the new space for
  // huge pages; freeing the block keeps it inside the heap (nothing is trimmed), so the mark stays.
  void* probe = std::malloc(2 * kHugePage);
  if (probe == nullptr) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(probe);
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t aligned = (begin + kHugePage - 1) & ~(kHugePage - 1);
  if (end > aligned + kHugePage)
    madvise(reinterpret_cast<void*>(aligned), (end - aligned) & ~(kHugePage - 1), MADV_HUGEPAGE);
  std::free(probe);
  mallopt(M_TOP_PAD, static_cast<int>(kDefaultTopPad));
}

}  // namespace cairn::cli
