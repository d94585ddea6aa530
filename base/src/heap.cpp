#include "basso/base/heap.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#endif

namespace basso {

void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
  // Grow the heap by its slack now and ask for transparent huge pages over it (what the tunable
  // glibc.malloc.hugetlb=1 does, which a running process cannot set): a fresh 2 MiB is then one
  // page fault instead of 512. Harmless where THP is off or the heap is not grown by brk.
  const auto before = reinterpret_cast<std::uintptr_t>(sbrk(0));
  // Volatile, or the compiler may drop the pair. NOLINTNEXTLINE(cppcoreguidelines-no-malloc)
  void* volatile probe = std::malloc(1 << 20);
  std::free(probe);  // NOLINT(cppcoreguidelines-no-malloc): the heap keeps what it grew
  const auto after = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const std::uintptr_t start = (before + page - 1) / page * page;
  if (after > start)
    madvise(reinterpret_cast<void*>(start), after - start,
            MADV_HUGEPAGE);  // NOLINT(performance-no-int-to-ptr)
#endif
}

}  // namespace basso
