#include "basso/base/heap.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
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
  char* const before = static_cast<char*>(sbrk(0));
  // sbrk's error value. NOLINTNEXTLINE(performance-no-int-to-ptr)
  if (before == reinterpret_cast<char*>(-1)) return;
  // Volatile, or the compiler may drop the pair. NOLINTNEXTLINE(cppcoreguidelines-no-malloc)
  void* volatile probe = std::malloc(1 << 20);
  std::free(probe);  // NOLINT(cppcoreguidelines-no-malloc): the heap keeps what it grew
  char* const after = static_cast<char*>(sbrk(0));
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  char* const start = before + (page - reinterpret_cast<std::uintptr_t>(before) % page) % page;
  if (after > start) madvise(start, static_cast<std::size_t>(after - start), MADV_HUGEPAGE);
#endif
}

}  // namespace basso
