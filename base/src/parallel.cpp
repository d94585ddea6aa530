#include "basso/base/parallel.h"

#include "worker_pool.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace basso {
namespace {

thread_local const Executor* current = nullptr;

int hardware_threads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

ThreadExecutor::ThreadExecutor(int threads)
    : threads_(threads > 0 ? threads : hardware_threads()) {}

void ThreadExecutor::run(int workers, const std::function<void(int)>& work) const {
  detail::run_on_pool(workers, work);
}

void SerialExecutor::run(int workers, const std::function<void(int)>& work) const {
  for (int w = 0; w < workers; ++w) work(w);
}

const Executor& current_executor() {
  static const ThreadExecutor every_core;
  return current ? *current : every_core;
}

ExecutorScope::ExecutorScope(const Executor& executor) : previous_(current) { current = &executor; }
ExecutorScope::~ExecutorScope() { current = previous_; }

int parallel_workers(int n, const ParallelOptions& o) {
  const Executor& ex = o.executor ? *o.executor : current_executor();
  int workers = ex.concurrency();
  if (o.max_workers > 0) workers = std::min(workers, o.max_workers);
  const std::size_t items = static_cast<std::size_t>(std::max(0, n));
  const std::size_t per = std::max<std::size_t>(1, o.min_items_per_worker);
  workers = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(workers),
                                                   std::max<std::size_t>(1, items / per)));
  const int units = o.chunk > 0 ? (n + o.chunk - 1) / o.chunk : n;
  return std::clamp(workers, 1, std::max(1, units));
}

void parallel_for(int n, const std::function<void(int, int, int)>& body, const ParallelOptions& o) {
  if (n <= 0) return;
  const Executor& ex = o.executor ? *o.executor : current_executor();
  const int workers = parallel_workers(n, o);
  if (o.chunk <= 0) {
    const auto band = [&](int w) {
      return static_cast<int>(static_cast<long long>(n) * w / workers);
    };
    if (workers == 1) return body(0, n, 0);
    ex.run(workers, [&](int w) { body(band(w), band(w + 1), w); });
    return;
  }
  std::atomic<int> next{0};
  ex.run(workers, [&](int w) {
    for (;;) {
      const int begin = next.fetch_add(o.chunk);
      if (begin >= n) return;
      body(begin, std::min(n, begin + o.chunk), w);
    }
  });
}

}  // namespace basso
