// Makhoul's DCT through a real FFT of the same length (see dct_rows.h). With v the even samples
// followed by the odd ones reversed, v_j = x_2j, v_(n−1−j) = x_(2j+1), and V = FFT(v):
//   Y_k = 2 Re(e^(−iπk/2n) V_k),   and back   V_k = e^(iπk/2n) (Y_k − i Y_(n−k)) / 2  (Y_n = 0).
// FFTW r2c / c2r plans for a block of kBlock rows are made once per length and planning mode
// (set_fft_planning) and re-executed on per-thread scratch with the new-array interface (FFTW
// manual 4.6, thread-safe).

#include "dct_rows.h"

#include "basso/core/poisson.h"

#include <fftw3.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "fast_math.h"
#include "parallel_rows.h"

namespace basso::detail {
namespace {

constexpr int kBlock = 16;  // rows per FFT batch: 16 × 64 floats = one cache line per column

std::mutex& planner_mutex() {  // FFTW's planner is not thread-safe (manual 5.4)
  static std::mutex mutex;
  return mutex;
}

struct FftwDeleter {
  void operator()(void* p) const { fftwf_free(p); }
};
template <class T>
using FftwArray = std::unique_ptr<T[], FftwDeleter>;

template <class T>
FftwArray<T> fftw_array(std::size_t count) {
  auto* p = static_cast<T*>(fftwf_malloc(sizeof(T) * std::max<std::size_t>(count, 1)));
  if (p == nullptr) throw std::bad_alloc();
  return FftwArray<T>(p);
}

// Plans and twiddles for one transform length.
struct LengthPlans {
  int n = 0;
  unsigned flags = FFTW_ESTIMATE;
  int spectrum = 0;  // n / 2 + 1 complex values per row
  fftwf_plan forward = nullptr;
  fftwf_plan backward = nullptr;
  std::vector<float> cos_t, sin_t;  // cos, sin of πk/(2n), k ≤ n/2

  LengthPlans() = default;
  LengthPlans(const LengthPlans&) = delete;
  LengthPlans& operator=(const LengthPlans&) = delete;
  ~LengthPlans() {
    std::lock_guard lock(planner_mutex());
    if (forward != nullptr) fftwf_destroy_plan(forward);
    if (backward != nullptr) fftwf_destroy_plan(backward);
  }
};

std::shared_ptr<LengthPlans> make_plans(int n, unsigned flags) {
  auto p = std::make_shared<LengthPlans>();
  p->n = n;
  p->flags = flags;
  p->spectrum = n / 2 + 1;
  for (int k = 0; k <= n / 2; ++k) {
    const double theta = std::numbers::pi * k / (2.0 * n);
    p->cos_t.push_back(static_cast<float>(std::cos(theta)));
    p->sin_t.push_back(static_cast<float>(std::sin(theta)));
  }
  auto real = fftw_array<float>(static_cast<std::size_t>(kBlock) * n);
  auto complex = fftw_array<fftwf_complex>(static_cast<std::size_t>(kBlock) * p->spectrum);
  const int length[1] = {n};
  std::lock_guard lock(planner_mutex());
  p->forward = fftwf_plan_many_dft_r2c(1, length, kBlock, real.get(), nullptr, 1, n, complex.get(),
                                       nullptr, 1, p->spectrum, flags);
  p->backward = fftwf_plan_many_dft_c2r(1, length, kBlock, complex.get(), nullptr, 1, p->spectrum,
                                        real.get(), nullptr, 1, n, flags);
  if (p->forward == nullptr || p->backward == nullptr)
    throw std::runtime_error("FFTW could not plan a real FFT of length " + std::to_string(n));
  return p;
}

// Cached by length, most recently used first; shared_ptr keeps an evicted entry alive for the
// transforms still using it.
std::atomic<FftPlanning> planning_mode{FftPlanning::estimate};

std::shared_ptr<const LengthPlans> plans_for(int n) {
  const unsigned flags = planning_mode.load() == FftPlanning::measure ? unsigned{FFTW_MEASURE}
                                                                      : unsigned{FFTW_ESTIMATE};
  static std::mutex cache_mutex;
  static std::vector<std::shared_ptr<LengthPlans>> cache;
  constexpr std::size_t kMaxCached = 12;
  std::lock_guard lock(cache_mutex);
  auto hit = std::find_if(cache.begin(), cache.end(),
                          [&](const auto& p) { return p->n == n && p->flags == flags; });
  if (hit != cache.end()) {
    std::rotate(cache.begin(), hit, hit + 1);
    return cache.front();
  }
  cache.insert(cache.begin(), make_plans(n, flags));
  if (cache.size() > kMaxCached) cache.pop_back();
  return cache.front();
}

// Writes the count staged rows (length n) to rows first_row… of out, or to those columns when
// transposing (out is n × rows).
void store_block(const float* staged, int count, int n, int first_row, int rows, bool transpose,
                 float* out) {
  if (!transpose) {
    for (int i = 0; i < count; ++i)
      std::memcpy(out + static_cast<std::size_t>(first_row + i) * n,
                  staged + static_cast<std::size_t>(i) * n,
                  sizeof(float) * static_cast<std::size_t>(n));
    return;
  }
  for (int k = 0; k < n; ++k) {
    float* column = out + static_cast<std::size_t>(k) * rows + first_row;
    for (int i = 0; i < count; ++i) column[i] = staged[static_cast<std::size_t>(i) * n + k];
  }
}

// v = Makhoul's reordering of x: even samples ascending, then odd samples descending.
BASSO_VECTOR_CLONES
void reorder(const float* x, int n, float* v) {
  const int evens = (n + 1) / 2, odds = n / 2;
  for (int j = 0; j < evens; ++j) v[j] = x[2 * j];
  float* tail = v + n - 1;
  for (int j = 0; j < odds; ++j) tail[-j] = x[2 * j + 1];
}

// x from Makhoul's reordering v (the inverse of reorder).
BASSO_VECTOR_CLONES
void unreorder(const float* v, int n, float* x) {
  const int evens = (n + 1) / 2, odds = n / 2;
  for (int j = 0; j < evens; ++j) x[2 * j] = v[j];
  const float* tail = v + n - 1;
  for (int j = 0; j < odds; ++j) x[2 * j + 1] = tail[-j];
}

// Y_k = 2 Re(e^(−iπk/2n) V_k) for k and n−k from V_k (V interleaved re, im; k ≤ n/2).
BASSO_VECTOR_CLONES
void dct2_twiddle(const float* V, int n, const float* cos_t, const float* sin_t, float* y) {
  y[0] = 2.0f * V[0];
  const int pairs = (n - 1) / 2;  // k = 1 … pairs has n − k > k
  float* tail = y + n;
  for (int k = 1; k <= pairs; ++k) {
    const float a = V[2 * k], b = V[2 * k + 1], c = cos_t[k], s = sin_t[k];
    y[k] = 2.0f * (c * a + s * b);
    tail[-k] = 2.0f * (s * a - c * b);
  }
  if (n % 2 == 0 && n > 0) {
    const int k = n / 2;
    y[k] = 2.0f * (cos_t[k] * V[2 * k] + sin_t[k] * V[2 * k + 1]);
  }
}

// V_k = e^(iπk/2n) (Y_k − i Y_(n−k)) / 2, k ≤ n/2 (V interleaved re, im).
BASSO_VECTOR_CLONES
void dct3_twiddle(const float* y, int n, const float* cos_t, const float* sin_t, float* V) {
  V[0] = 0.5f * y[0];
  V[1] = 0.0f;
  const int pairs = (n - 1) / 2;
  const float* tail = y + n;
  for (int k = 1; k <= pairs; ++k) {
    const float a = y[k], b = tail[-k], c = cos_t[k], s = sin_t[k];
    V[2 * k] = 0.5f * (c * a + s * b);
    V[2 * k + 1] = 0.5f * (s * a - c * b);
  }
  if (n % 2 == 0 && n > 0) {
    const int k = n / 2;
    V[2 * k] = 0.5f * (cos_t[k] + sin_t[k]) * y[k];
    V[2 * k + 1] = 0.0f;
  }
}

// y_k ← y_k · scale / (across + along_k): the Poisson division by the Laplacian's eigenvalue.
// along_k < 0 for k ≥ 1 and across ≤ 0, so only (across, k) = (0, 0) — the constant mode — is 0/0;
// it is set to 0 (the solution's mean).
BASSO_VECTOR_CLONES
void divide_by_eigenvalues(float* y, int n, float across, const float* along, float scale) {
  y[0] = across != 0.0f ? y[0] * (scale / across) : 0.0f;
  for (int k = 1; k < n; ++k) y[k] *= scale / (across + along[k]);
}

// The same with the factor 1 − cut·band_across·band_along[k] of a SpectralCut.
BASSO_VECTOR_CLONES
void divide_and_cut(float* y, int n, float across, const float* along, float scale,
                    float band_across, const float* band_along, float cut) {
  const float c = cut * band_across;
  y[0] = across != 0.0f ? y[0] * (scale / across) * (1.0f - c * band_along[0]) : 0.0f;
  for (int k = 1; k < n; ++k) y[k] *= scale / (across + along[k]) * (1.0f - c * band_along[k]);
}

// Splits [0, rows) into blocks of kBlock rows over the workers; body(first_row, count, scratch).
template <class Body>
void for_blocks(int rows, int n, int workers, const LengthPlans& plans, Body&& body) {
  const int blocks = (rows + kBlock - 1) / kBlock;
  parallel_rows(blocks, std::min(workers, blocks), [&](int b0, int b1, int) {
    auto real = fftw_array<float>(static_cast<std::size_t>(kBlock) * n);
    auto staged = fftw_array<float>(static_cast<std::size_t>(kBlock) * n);
    auto complex = fftw_array<fftwf_complex>(static_cast<std::size_t>(kBlock) * plans.spectrum);
    for (int b = b0; b < b1; ++b) {
      const int first = b * kBlock;
      body(first, std::min(kBlock, rows - first), real.get(), staged.get(), complex.get());
    }
  });
}

}  // namespace

void dct2_rows(const float* in, float* out, int rows, int n, bool transpose, int workers) {
  const auto plans = plans_for(n);
  const LengthPlans& p = *plans;
  for_blocks(rows, n, workers, p, [&](int first, int count, float* v, float* y, fftwf_complex* V) {
    for (int i = 0; i < kBlock; ++i) {  // rows past the end are zero
      float* vi = v + static_cast<std::size_t>(i) * n;
      if (i < count)
        reorder(in + static_cast<std::size_t>(first + i) * n, n, vi);
      else
        std::fill(vi, vi + n, 0.0f);
    }
    fftwf_execute_dft_r2c(p.forward, v, V);
    for (int i = 0; i < count; ++i)
      dct2_twiddle(&V[static_cast<std::size_t>(i) * p.spectrum][0], n, p.cos_t.data(),
                   p.sin_t.data(), y + static_cast<std::size_t>(i) * n);
    store_block(y, count, n, first, rows, transpose, out);
  });
}

void dct3_rows(const float* in, float* out, int rows, int n, bool transpose, int workers,
               const float* eigen_along, const float* eigen_across, float scale, SpectralCut band) {
  const auto plans = plans_for(n);
  const LengthPlans& p = *plans;
  for_blocks(rows, n, workers, p, [&](int first, int count, float* v, float* y, fftwf_complex* V) {
    for (int i = 0; i < kBlock; ++i) {
      float* Vi = &V[static_cast<std::size_t>(i) * p.spectrum][0];
      if (i >= count) {
        std::fill(Vi, Vi + 2 * p.spectrum, 0.0f);
        continue;
      }
      const float* Y = in + static_cast<std::size_t>(first + i) * n;
      if (eigen_along != nullptr) {  // fused Poisson step: Y / eigenvalue, staged in y
        float* staged = y + static_cast<std::size_t>(i) * n;
        std::memcpy(staged, Y, sizeof(float) * static_cast<std::size_t>(n));
        if (band.along != nullptr)
          divide_and_cut(staged, n, eigen_across[first + i], eigen_along, scale,
                         band.across[first + i], band.along, band.cut);
        else
          divide_by_eigenvalues(staged, n, eigen_across[first + i], eigen_along, scale);
        Y = staged;
      }
      dct3_twiddle(Y, n, p.cos_t.data(), p.sin_t.data(), Vi);
    }
    fftwf_execute_dft_c2r(p.backward, V, v);  // c2r overwrites V, which is rebuilt per block
    for (int i = 0; i < count; ++i)
      unreorder(v + static_cast<std::size_t>(i) * n, n, y + static_cast<std::size_t>(i) * n);
    store_block(y, count, n, first, rows, transpose, out);
  });
}

}  // namespace basso::detail

namespace basso {
void set_fft_planning(FftPlanning planning) { detail::planning_mode.store(planning); }
FftPlanning fft_planning() { return detail::planning_mode.load(); }
}  // namespace basso
