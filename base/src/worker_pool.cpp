// The worker pool (see worker_pool.h). Each worker owns two counters: `assigned`, bumped by the
// caller that hands it a task, and `finished`, set to the same value by the worker when the task
// has returned. A caller owns the workers it took from the idle list until it has read their
// results and put them back, so no task, result or counter is ever shared by two callers.

#include "worker_pool.h"

#include <pthread.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "basso/base/parallel.h"

namespace basso::detail {
namespace {

// Sleeps on `counter` until ready() (every change of what ready() reads is a store to `counter`
// followed by a notify). std::atomic::wait spins briefly before it sleeps on a futex.
template <class Ready>
void await(const std::atomic<std::uint32_t>& counter, Ready&& ready) {
  for (;;) {
    const std::uint32_t seen = counter.load(std::memory_order_acquire);
    if (ready()) return;
    counter.wait(seen, std::memory_order_acquire);
  }
}

// work(index) with a serial current executor (no nested threads); its exception, if any, into
// `error` unless that already holds one.
void run_task(const std::function<void(int)>& work, int index, std::exception_ptr& error) {
  static const SerialExecutor serial;
  const ExecutorScope nested(serial);
  try {
    work(index);
  } catch (...) {
    if (!error) error = std::current_exception();
  }
}

struct Worker {
  std::atomic<std::uint32_t> assigned{0};
  std::atomic<std::uint32_t> finished{0};
  const std::function<void(int)>* work = nullptr;  // written by the owner before `assigned`
  int index = 0;
  std::exception_ptr error;  // written by the worker before `finished`

  void loop() {
    std::uint32_t done = 0;
    for (;;) {
      await(assigned, [&] { return assigned.load(std::memory_order_acquire) != done; });
      done = assigned.load(std::memory_order_acquire);
      run_task(*work, index, error);  // error is null: the owner cleared it
      finished.store(done, std::memory_order_release);
      finished.notify_one();
    }
  }
};

class Pool {
 public:
  // Up to `count` idle workers (started as needed, within kMaxPoolThreads), now the caller's.
  std::vector<Worker*> take(int count) {
    std::vector<Worker*> taken;
    const std::lock_guard lock(mutex_);
    while (static_cast<int>(taken.size()) < count) {
      if (!idle_.empty()) {
        taken.push_back(idle_.back());
        idle_.pop_back();
        continue;
      }
      if (static_cast<int>(all_.size()) >= kMaxPoolThreads) break;
      auto worker = std::make_unique<Worker>();
      Worker* w = worker.get();
      try {
        std::thread([w] { w->loop(); }).detach();  // lives as long as the process
      } catch (const std::system_error&) {
        break;  // no thread to be had: the caller runs the rest itself
      }
      all_.push_back(std::move(worker));
      taken.push_back(w);
    }
    return taken;
  }

  void give_back(const std::vector<Worker*>& workers) {
    const std::lock_guard lock(mutex_);
    idle_.insert(idle_.end(), workers.begin(), workers.end());
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<Worker>> all_;
  std::vector<Worker*> idle_;
};

// Never destroyed: its threads outlive main(). A forked child gets a fresh, empty pool, since
// none of its parent's threads exist in it.
std::atomic<Pool*> the_pool{nullptr};

Pool& pool() {
  static const bool installed = [] {
    the_pool.store(new Pool);  // NOLINT(cppcoreguidelines-owning-memory): lives until exit
    pthread_atfork(nullptr, nullptr, [] { the_pool.store(new Pool); });  // NOLINT(same)
    return true;
  }();
  (void)installed;
  return *the_pool.load();
}

}  // namespace

void run_on_pool(int workers, const std::function<void(int)>& work) {
  std::vector<Worker*> helpers = pool().take(workers - 1);
  std::vector<std::uint32_t> tickets;
  tickets.reserve(helpers.size());
  for (std::size_t i = 0; i < helpers.size(); ++i) {
    Worker& w = *helpers[i];
    w.work = &work;
    w.index = static_cast<int>(i) + 1;
    w.error = nullptr;
    tickets.push_back(w.assigned.load(std::memory_order_relaxed) + 1);
    w.assigned.store(tickets.back(), std::memory_order_release);
    w.assigned.notify_one();
  }
  std::exception_ptr error;
  run_task(work, 0, error);
  for (int index = static_cast<int>(helpers.size()) + 1; index < workers; ++index)
    run_task(work, index, error);  // the pool is full: the rest here
  for (std::size_t i = 0; i < helpers.size(); ++i) {
    Worker& w = *helpers[i];
    await(w.finished, [&] { return w.finished.load(std::memory_order_acquire) == tickets[i]; });
    if (w.error && !error) error = w.error;
    w.error = nullptr;
  }
  pool().give_back(helpers);
  if (error) std::rethrow_exception(error);
}

}  // namespace basso::detail
