#pragma once
// Cooperative cancellation for long computations (relief, CL maps, toolpaths, dry runs).
//
// A caller keeps a CancelToken and hands copies to the work (an options member); copies share one
// flag. The work polls `cancelled()` at points where stopping is cheap (between rows, passes,
// operations, moves in blocks), and returns `fail(ErrorCode::cancelled, ...)` — never a partial
// result. A default-constructed token is its own flag, so work given none runs to the end.
// Polling is a relaxed atomic load: a few nanoseconds, cheap enough once per row.

#include <atomic>
#include <memory>

namespace basso {

class CancelToken {
 public:
  CancelToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}

  // Asks every holder of a copy to stop. Thread-safe; idempotent.
  void cancel() const noexcept { flag_->store(true, std::memory_order_relaxed); }
  bool cancelled() const noexcept { return flag_->load(std::memory_order_relaxed); }

  // Copies are equal (they share the flag).
  friend bool operator==(const CancelToken&, const CancelToken&) = default;

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

}  // namespace basso
