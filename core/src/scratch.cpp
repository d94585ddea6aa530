// Per-thread pool behind detail::Scratch (dct_poisson.h).

#include <algorithm>
#include <utility>
#include <vector>

#include "dct_poisson.h"

namespace basso::detail {
namespace {

struct PooledBuffer {
  std::unique_ptr<float[]> storage;
  std::size_t capacity = 0;
};

constexpr std::size_t kPoolSize = 6;  // the relief pipeline holds at most 4 at once

std::vector<PooledBuffer>& pool() {
  thread_local std::vector<PooledBuffer> buffers;
  return buffers;
}

}  // namespace

Scratch::Scratch(std::size_t count) : count_(count) {
  auto& buffers = pool();
  // The smallest pooled buffer that is large enough, else a new one.
  auto best = buffers.end();
  for (auto it = buffers.begin(); it != buffers.end(); ++it)
    if (it->capacity >= count && (best == buffers.end() || it->capacity < best->capacity))
      best = it;
  if (best != buffers.end()) {
    storage_ = std::move(best->storage);
    capacity_ = best->capacity;
    buffers.erase(best);
    return;
  }
  capacity_ = std::max<std::size_t>(count, 1);
  storage_ = std::make_unique_for_overwrite<float[]>(capacity_);
}

Scratch::~Scratch() {
  if (!storage_ || capacity_ > kMaxRetainedFloats) return;
  auto& buffers = pool();
  if (buffers.size() >= kPoolSize) {  // drop the smallest to keep the most useful ones
    auto smallest =
        std::min_element(buffers.begin(), buffers.end(),
                         [](const auto& a, const auto& b) { return a.capacity < b.capacity; });
    if (smallest->capacity >= capacity_) return;
    buffers.erase(smallest);
  }
  buffers.push_back({std::move(storage_), capacity_});
}

}  // namespace basso::detail
