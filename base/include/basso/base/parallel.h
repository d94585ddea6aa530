#pragma once
// One parallel loop over an injectable executor. Libraries (relief, CL maps, strategies, dry
// runs) split their loops with parallel_for and never start threads of their own, so whoever runs
// them decides how many cores they get: by default every hardware thread; the daemon gives each
// generation worker its share (ExecutorScope), so two jobs at once do not oversubscribe the
// machine.
//
// Inside a parallel_for task, the current executor is serial: a nested loop runs on its task's
// thread instead of multiplying the threads.

#include <cstddef>
#include <functional>

namespace basso {

class Executor {
 public:
  virtual ~Executor() = default;
  // The most workers a loop should use (>= 1).
  virtual int concurrency() const = 0;
  // Runs work(0) .. work(workers - 1), each exactly once, work(0) on the calling thread and the
  // others concurrently, and returns when all have returned. An exception reaches the caller
  // (ThreadExecutor: the first one, once every worker has returned). 1 <= workers <=
  // concurrency().
  virtual void run(int workers, const std::function<void(int worker)>& work) const = 0;
};

// `threads` workers at most (0 = one per hardware thread): the caller and threads of a pool kept
// for the whole process and shared by every ThreadExecutor (base/src/worker_pool.h says why).
class ThreadExecutor final : public Executor {
 public:
  explicit ThreadExecutor(int threads = 0);
  int concurrency() const override { return threads_; }
  void run(int workers, const std::function<void(int worker)>& work) const override;

 private:
  int threads_;
};

// Everything on the calling thread.
class SerialExecutor final : public Executor {
 public:
  int concurrency() const override { return 1; }
  void run(int workers, const std::function<void(int worker)>& work) const override;
};

// The calling thread's executor: the innermost ExecutorScope's, else a ThreadExecutor over every
// hardware thread (serial inside a parallel_for task).
const Executor& current_executor();

// Makes `executor` the calling thread's executor until the scope ends. Not copyable; nest freely.
class ExecutorScope {
 public:
  explicit ExecutorScope(const Executor& executor);
  ~ExecutorScope();
  ExecutorScope(const ExecutorScope&) = delete;
  ExecutorScope& operator=(const ExecutorScope&) = delete;

 private:
  const Executor* previous_;
};

struct ParallelOptions {
  // Workers at most; 0 = the executor's concurrency. Range >= 0.
  int max_workers = 0;
  // 0: one contiguous band per worker (band w = [n·w/W, n·(w+1)/W)), for loops whose result must
  // not depend on the split. > 0: chunks of this many items pulled by the workers as they finish
  // (uneven work). Range >= 0.
  int chunk = 0;
  // Fewer workers when there is little work: at most one per this many items. Default 1.
  std::size_t min_items_per_worker = 1;
  // The executor; nullptr = current_executor().
  const Executor* executor = nullptr;
};

// Calls body(begin, end, worker) on disjoint ranges covering [0, n); returns when all are done.
// worker is in [0, workers) and no two concurrent calls share it (for per-worker scratch).
// The first exception a body throws is rethrown here once every range has returned.
void parallel_for(int n, const std::function<void(int begin, int end, int worker)>& body,
                  const ParallelOptions& options = {});

// The workers parallel_for would use for n items with `options`.
int parallel_workers(int n, const ParallelOptions& options = {});

}  // namespace basso
