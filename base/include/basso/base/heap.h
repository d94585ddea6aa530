#pragma once
// Heap tuning for short-lived processes. A relief run allocates and frees a series of large
// buffers (the mesh soup, the welded mesh, the sparse matrix, the z-buffer, the PNG rows); glibc
// maps each large one fresh and unmaps it when freed, so the kernel zeroes every page again for
// the next stage (on a 1 M-triangle mesh relief, ~130 000 page faults, a quarter of the CPU
// time). keep_freed_memory() makes later buffers reuse the freed pages instead.

namespace basso {

// Serves allocations up to 32 MiB (glibc's largest mmap threshold) from the heap and keeps up to
// 1 GiB of freed heap instead of returning it to the kernel, with 64 MiB of slack per heap
// growth; grows the heap by that slack at once and marks it for transparent huge pages (one
// fault per fresh 2 MiB: a 1 MP photo relief takes ~900 page faults instead of ~3 900). For
// processes that run one job and exit (the basso command, benchmarks), not for the long-running
// daemon. Does nothing where the C library has no such settings.
void keep_freed_memory();

}  // namespace basso
