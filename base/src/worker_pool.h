#pragma once
// Private: the process-wide worker threads behind ThreadExecutor (basso/base/parallel.h).
//
// Threads are started once and kept, as OpenMP and TBB keep theirs. Starting one per loop costs
// tens of microseconds, and on a scheduler that packs busy threads onto few CPUs (as the guest
// kernel of the 2-vCPU VM in docs/performance.md does) a thread just started runs on its
// parent's CPU until the load balancer moves it: milliseconds, as long as a whole loop of the
// relief pipeline. Measured there: a bilateral filter of 1001 × 1001 samples split over two
// threads started for it took as long as on one (perf stat: 1.0 CPUs utilised); over kept
// threads, woken through a futex (std::atomic::wait), the relief's loops ran on both CPUs.

#include <functional>

namespace basso::detail {

// Runs work(0) on the calling thread and work(1) … work(workers − 1) concurrently on pool
// threads, and returns when all have returned. Each task runs with a serial current executor.
// The first exception any task threw is rethrown here, after all have returned (the caller's
// own first). Thread-safe: concurrent callers get distinct workers; the pool grows to what is
// asked of it at once (at most kMaxPoolThreads; past that the caller runs the rest itself).
void run_on_pool(int workers, const std::function<void(int)>& work);

inline constexpr int kMaxPoolThreads = 256;

}  // namespace basso::detail
