// Per-thread pool behind detail::Scratch (dct_poisson.h).

#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

#include "dct_poisson.h"

namespace basso::detail {
namespace {

struct PooledBuffer {
  std::unique_ptr<float[], ScratchDeleter> storage;
  std::size_t capacity = 0;
};

constexpr std::size_t kHugePage = std::size_t{2} << 20;

// `count` floats, uninitialised. Buffers of a huge page or more are aligned to 2 MiB and marked
// MADV_HUGEPAGE, so the kernel backs them with transparent huge pages where it can: a fresh 4 MiB
// buffer then costs 2 page faults instead of 1024 (a one-shot `basso relief` touches only fresh
// pages). madvise failing (THP off) is harmless.
float* allocate_floats(std::size_t count) {
  const std::size_t bytes = count * sizeof(float);
  if (bytes < kHugePage) {
    auto* p = static_cast<float*>(std::malloc(bytes));
    if (p == nullptr) throw std::bad_alloc();
    return p;
  }
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  auto* p = static_cast<float*>(std::aligned_alloc(kHugePage, rounded));
  if (p == nullptr) throw std::bad_alloc();
  madvise(p, rounded, MADV_HUGEPAGE);
  return p;
}

constexpr std::size_t kPoolSize = 6;  // the relief pipeline holds at most 5 at once

std::vector<PooledBuffer>& pool() {
  thread_local std::vector<PooledBuffer> buffers;
  return buffers;
}

}  // namespace

void ScratchDeleter::operator()(float* p) const { std::free(p); }

void release_scratch_pool() { pool().clear(); }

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
  storage_.reset(allocate_floats(capacity_));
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
