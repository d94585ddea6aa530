#pragma once
// A minimal parallel loop for the CL map: tasks [0, n) in chunks, pulled by `threads` workers
// (the caller is one of them). Private to basso_cam.

#include "basso/base/parallel.h"

namespace basso::cam::detail {

// Calls body(begin, end) on disjoint chunks of [0, n) of at most `chunk` items.
template <class Body>
void parallel_chunks(int n, int chunk, int threads, const Body& body) {
  const ThreadExecutor executor(threads);
  parallel_for(n, [&](int begin, int end, int) { body(begin, end); },
               {.chunk = chunk, .executor = &executor});
}

}  // namespace basso::cam::detail
