#pragma once
// Split a loop over rows into contiguous bands, one per worker (base's parallel_for), the caller
// working on the first band. Small jobs run on the calling thread only: starting a thread costs
// tens of microseconds, more than a few thousand samples of work.

#include <algorithm>
#include <cstddef>

#include "basso/base/parallel.h"

namespace basso::detail {

// Worker count for `threads` (0 = the current executor's share), never more than one per
// `min_samples` of work and never more than `rows`.
inline int worker_count(int threads, int rows, std::size_t samples,
                        std::size_t min_samples = 1u << 15) {
  int n = threads > 0 ? threads : current_executor().concurrency();
  n = std::min<std::size_t>(static_cast<std::size_t>(n),
                            std::max<std::size_t>(1, samples / min_samples));
  return std::clamp(n, 1, std::max(1, rows));
}

// Calls body(row_begin, row_end, worker) for `workers` contiguous bands covering [0, rows).
template <class Body>
void parallel_rows(int rows, int workers, Body&& body) {
  workers = std::clamp(workers, 1, std::max(1, rows));
  if (workers == 1) {
    body(0, rows, 0);
    return;
  }
  const ThreadExecutor threads(workers);  // the count was chosen from the caller's share
  parallel_for(rows, body, {.executor = &threads});
}

}  // namespace basso::detail
