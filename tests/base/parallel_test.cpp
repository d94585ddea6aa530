// parallel_for over an injected executor: every item exactly once, bands independent of timing,
// the executor's share respected, nested loops serial; ThreadExecutor's kept worker threads:
// reused, shared by concurrent callers, exceptions passed on, usable in a forked child.
#include "basso/base/parallel.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace basso {
namespace {

// An executor that counts its runs and the most workers it was asked for, then runs them on
// real threads (as ThreadExecutor does).
class CountingExecutor final : public Executor {
 public:
  explicit CountingExecutor(int threads) : threads_(threads), inner_(threads) {}
  int concurrency() const override { return threads_; }
  void run(int workers, const std::function<void(int)>& work) const override {
    ++runs;
    most = std::max(most.load(), workers);
    inner_.run(workers, work);
  }
  mutable std::atomic<int> runs{0}, most{0};

 private:
  int threads_;
  ThreadExecutor inner_;
};

TEST(ParallelFor, CoversEveryItemOnceInBandsAndInChunks) {
  for (int chunk : {0, 1, 7, 64})
    for (int n : {1, 2, 5, 100, 1001}) {
      ThreadExecutor four(4);
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
      parallel_for(n,
                   [&](int b, int e, int) {
                     ASSERT_LE(0, b);
                     ASSERT_LT(b, e);
                     ASSERT_LE(e, n);
                     for (int i = b; i < e; ++i) ++hits[static_cast<std::size_t>(i)];
                   },
                   {.chunk = chunk, .executor = &four});
      for (int i = 0; i < n; ++i)
        ASSERT_EQ(hits[static_cast<std::size_t>(i)], 1)
            << "n " << n << " chunk " << chunk << " item " << i;
    }
}

TEST(ParallelFor, BandsAreTheSameWhateverTheTiming) {
  ThreadExecutor three(3);
  std::mutex m;
  std::set<std::pair<int, int>> bands;
  parallel_for(10,
               [&](int b, int e, int) {
                 std::lock_guard lock(m);
                 bands.insert({b, e});
               },
               {.executor = &three});
  EXPECT_EQ(bands, (std::set<std::pair<int, int>>{{0, 3}, {3, 6}, {6, 10}}));
}

TEST(ParallelFor, UsesTheInjectedExecutorAndItsShare) {
  CountingExecutor two(2);
  std::atomic<int> max_worker{-1};
  parallel_for(1000, [&](int, int, int w) { max_worker = std::max(max_worker.load(), w); },
               {.executor = &two});
  EXPECT_EQ(two.runs, 1);
  EXPECT_EQ(two.most, 2);
  EXPECT_EQ(max_worker, 1);
  // Through the scope, as the daemon hands each generation worker its share.
  CountingExecutor share(3);
  {
    ExecutorScope scope(share);
    EXPECT_EQ(&current_executor(), &share);
    parallel_for(1000, [](int, int, int) {});
  }
  EXPECT_EQ(share.runs, 1);
  EXPECT_EQ(share.most, 3);
  EXPECT_NE(&current_executor(), &share);
}

TEST(ParallelFor, LittleWorkStaysOnTheCallingThread) {
  CountingExecutor four(4);
  const auto caller = std::this_thread::get_id();
  parallel_for(100,
               [&](int b, int e, int) {
                 EXPECT_EQ(std::this_thread::get_id(), caller);
                 EXPECT_EQ(b, 0);
                 EXPECT_EQ(e, 100);
               },
               {.min_items_per_worker = 1000, .executor = &four});
  EXPECT_EQ(four.runs, 0);
  EXPECT_EQ(parallel_workers(100, {.max_workers = 2, .executor = &four}), 2);
  EXPECT_EQ(parallel_workers(3, {.chunk = 2, .executor = &four}), 2);
}

TEST(ParallelFor, NestedLoopsRunOnTheirTasksThread) {
  ThreadExecutor four(4);
  std::atomic<int> nested_on_other_thread{0};
  parallel_for(4,
               [&](int, int, int) {
                 EXPECT_EQ(current_executor().concurrency(), 1);
                 const auto me = std::this_thread::get_id();
                 parallel_for(100, [&](int, int, int) {
                   if (std::this_thread::get_id() != me) ++nested_on_other_thread;
                 });
               },
               {.executor = &four});
  EXPECT_EQ(nested_on_other_thread, 0);
}

TEST(SerialExecutor, RunsWorkersInOrderOnTheCaller) {
  SerialExecutor serial;
  std::vector<int> order;
  serial.run(3, [&](int w) { order.push_back(w); });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(ThreadExecutor(0).concurrency(),
            static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

TEST(ThreadExecutor, KeepsItsThreadsAcrossRuns) {
  // Every run after the first finds the same threads: the pool does not start one per loop.
  ThreadExecutor three(3);
  std::mutex m;
  std::set<std::thread::id> seen;
  for (int run = 0; run < 50; ++run)
    three.run(3, [&](int) {
      const std::lock_guard lock(m);
      seen.insert(std::this_thread::get_id());
    });
  // The caller plus the workers this test needed at once; other tests' idle workers may serve
  // too, but never one new thread per run.
  EXPECT_GE(seen.size(), 2u);
  EXPECT_LT(seen.size(), 10u);
}

TEST(ThreadExecutor, ConcurrentCallersEachGetEveryItemOnce) {
  std::vector<std::thread> callers;
  callers.reserve(4);
  std::atomic<int> wrong{0};
  for (int c = 0; c < 4; ++c)
    callers.emplace_back([&, c] {
      ThreadExecutor three(3);
      for (int run = 0; run < 100; ++run) {
        const int n = 50 + c * 7 + run;
        std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
        parallel_for(n,
                     [&](int b, int e, int) {
                       for (int i = b; i < e; ++i) ++hits[static_cast<std::size_t>(i)];
                     },
                     {.executor = &three});
        for (const auto& h : hits)
          if (h != 1) ++wrong;
      }
    });
  for (auto& t : callers) t.join();
  EXPECT_EQ(wrong, 0);
}

TEST(ThreadExecutor, RethrowsTheFirstExceptionAfterEveryWorkerReturned) {
  ThreadExecutor four(4);
  std::atomic<int> returned{0};
  const auto run = [&] {
    four.run(4, [&](int w) {
      std::this_thread::sleep_for(std::chrono::milliseconds(w == 3 ? 20 : 0));
      ++returned;
      if (w == 1 || w == 2) throw std::runtime_error("worker " + std::to_string(w));
    });
  };
  EXPECT_THROW(run(), std::runtime_error);
  EXPECT_EQ(returned, 4);  // the slow worker had returned before the exception came out
  // The pool is whole afterwards.
  std::atomic<int> sum{0};
  parallel_for(1000, [&](int b, int e, int) { sum += e - b; }, {.executor = &four});
  EXPECT_EQ(sum, 1000);
}

TEST(ThreadExecutor, WorksInAForkedChild) {
  ThreadExecutor two(2);
  two.run(2, [](int) {});  // the parent's pool has a thread, which the child lacks
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::atomic<int> sum{0};
    parallel_for(1000, [&](int b, int e, int) { sum += e - b; }, {.executor = &two});
    ::_exit(sum == 1000 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace basso
