#pragma once
// A minimal parallel loop for the CL map: tasks [0, n) in chunks, pulled by `threads` workers
// (the caller is one of them). Private to basso_cam.

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace basso::cam::detail {

// Calls body(begin, end) on disjoint chunks of [0, n) of at most `chunk` items.
template <class Body>
void parallel_chunks(int n, int chunk, int threads, const Body& body) {
  std::atomic<int> next{0};
  const auto work = [&] {
    for (;;) {
      const int begin = next.fetch_add(chunk);
      if (begin >= n) return;
      body(begin, std::min(n, begin + chunk));
    }
  };
  threads = std::clamp(threads, 1, std::max(1, (n + chunk - 1) / chunk));
  std::vector<std::jthread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
}

}  // namespace basso::cam::detail
