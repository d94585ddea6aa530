#pragma once
// Private: the in-place DCT Poisson solve behind solve_poisson_neumann and make_bas_relief, and
// the per-thread scratch buffers the relief pipeline works in.

#include <cstddef>
#include <memory>

#include "basso/base/cancel.h"

namespace basso::detail {

struct ScratchDeleter {
  void operator()(float* p) const;  // std::free (see scratch.cpp's allocate_floats)
};

// An uninitialised float buffer taken from the calling thread's small pool and given back to it
// on destruction, so repeated reliefs of the same size touch no fresh pages (a 1024² relief
// otherwise spends ~20 % of its time in page faults). Buffers over kMaxRetainedFloats are freed
// instead of kept, which bounds what a thread holds on to. Move-only; not shared across threads.
class Scratch {
 public:
  static constexpr std::size_t kMaxRetainedFloats = std::size_t{1} << 23;  // 32 MiB
  explicit Scratch(std::size_t count);
  Scratch(Scratch&&) noexcept = default;
  Scratch& operator=(Scratch&&) = delete;
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch();

  float* data() { return storage_.get(); }
  const float* data() const { return storage_.get(); }
  std::size_t size() const { return count_; }

 private:
  std::unique_ptr<float[], ScratchDeleter> storage_;
  std::size_t capacity_ = 0;
  std::size_t count_ = 0;
};

// Frees every buffer the calling thread's pool holds (release_relief_buffers).
void release_scratch_pool();

// data (rows × cols) holds the divergence on entry and the zero-mean solution u of L u = div
// (Neumann Laplacian, see basso/core/poisson.h) on return. threads: workers (>= 1). Thread-safe.
// Returns false, `data` left half-transformed, when `cancel` was cancelled (polled between the
// four DCT passes).
// base_gain g < 1 also compresses the solution's large-scale part: u − (1 − g)·H_σ u with H_σ the
// heat kernel exp((σ²/2)·L) of the same Neumann Laplacian (a Gaussian-like blur of standard
// deviation σ = base_sigma_px samples, reflecting borders) — exact and free in the DCT basis, where
// it multiplies mode (k, l) by 1 − (1 − g)·exp((σ²/2)μ_k)·exp((σ²/2)μ_l).
bool solve_poisson_in_place(float* data, int rows, int cols, int threads,
                            const CancelToken& cancel = {}, double base_sigma_px = 0.0,
                            double base_gain = 1.0);

}  // namespace basso::detail
