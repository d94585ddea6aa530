// Makhoul's DCT through an FFT of the same length (see dct_rows.h). With v the even samples
// followed by the odd ones reversed, v_j = x_2j, v_(n−1−j) = x_(2j+1), and V = FFT(v):
//   Y_k = 2 Re(e^(−iπk/2n) V_k),   and back   V_k = e^(iπk/2n) (Y_k − i Y_(n−k)) / 2  (Y_n = 0).
// Two real rows a, b share one complex FFT, z = v_a + i v_b (Brigham, "The Fast Fourier
// Transform", 1974, §10.3): A_k = (Z_k + conj Z_(n−k)) / 2, B_k = (Z_k − conj Z_(n−k)) / 2i, and
// back Z_k = A_k + i B_k with A_(n−k) = conj A_k. FFTW's real FFTs of odd composite lengths
// (the default 1001-sample grid: 7·11·13) cost about 3× this (docs/performance.md).
// FFTW c2c plans for a block of kBlock rows (kBlock / 2 complex rows) are made once per length
// and planning mode (set_fft_planning) and re-executed on per-thread scratch with the new-array
// interface (FFTW manual 4.6, thread-safe).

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

constexpr int kBlock = 16;  // rows per FFT batch (even: two per complex row)
constexpr int kPairs = kBlock / 2;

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
  int spectrum = 0;  // n / 2 + 1 complex values per row's half spectrum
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
  const auto values = static_cast<std::size_t>(kPairs) * n;
  auto in = fftw_array<fftwf_complex>(values);
  auto out = fftw_array<fftwf_complex>(values);
  const int length[1] = {n};
  std::lock_guard lock(planner_mutex());
  p->forward = fftwf_plan_many_dft(1, length, kPairs, in.get(), nullptr, 1, n, out.get(), nullptr,
                                   1, n, FFTW_FORWARD, flags);
  p->backward = fftwf_plan_many_dft(1, length, kPairs, in.get(), nullptr, 1, n, out.get(), nullptr,
                                    1, n, FFTW_BACKWARD, flags);
  if (p->forward == nullptr || p->backward == nullptr)
    throw std::runtime_error("FFTW could not plan a complex FFT of length " + std::to_string(n));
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

// z = v_a + i v_b, with v Makhoul's reordering of a row: even samples ascending, then odd
// samples descending. b may be null (a zero row).
BASSO_VECTOR_CLONES
void reorder_pair(const float* a, const float* b, int n, float* z) {
  const int evens = (n + 1) / 2, odds = n / 2;
  float* tail = z + 2 * (n - 1);
  for (int j = 0; j < evens; ++j) z[2 * j] = a[2 * j];
  for (int j = 0; j < odds; ++j) tail[-2 * j] = a[2 * j + 1];
  if (b == nullptr) {
    for (int j = 0; j < n; ++j) z[2 * j + 1] = 0.0f;
    return;
  }
  for (int j = 0; j < evens; ++j) z[2 * j + 1] = b[2 * j];
  for (int j = 0; j < odds; ++j) tail[1 - 2 * j] = b[2 * j + 1];
}

// Rows a and b (b may be null: not wanted) from the real and imaginary parts of z, the inverse
// of reorder_pair.
BASSO_VECTOR_CLONES
void unreorder_pair(const float* z, int n, float* a, float* b) {
  const int evens = (n + 1) / 2, odds = n / 2;
  const float* tail = z + 2 * (n - 1);
  for (int j = 0; j < evens; ++j) a[2 * j] = z[2 * j];
  for (int j = 0; j < odds; ++j) a[2 * j + 1] = tail[-2 * j];
  if (b == nullptr) return;
  for (int j = 0; j < evens; ++j) b[2 * j] = z[2 * j + 1];
  for (int j = 0; j < odds; ++j) b[2 * j + 1] = tail[1 - 2 * j];
}

// The half spectra A_k, B_k (k ≤ n/2, interleaved re, im) of the two real rows packed in Z.
BASSO_VECTOR_CLONES
void split_pair(const float* Z, int n, float* A, float* B) {
  A[0] = Z[0];
  A[1] = 0.0f;
  B[0] = Z[1];
  B[1] = 0.0f;
  const float* tail = Z + 2 * n;  // tail[−2k] = Re Z_(n−k)
  for (int k = 1; k <= n / 2; ++k) {
    const float zr = Z[2 * k], zi = Z[2 * k + 1], wr = tail[-2 * k], wi = tail[1 - 2 * k];
    A[2 * k] = 0.5f * (zr + wr);
    A[2 * k + 1] = 0.5f * (zi - wi);
    B[2 * k] = 0.5f * (zi + wi);
    B[2 * k + 1] = 0.5f * (wr - zr);
  }
}

// Z_k = A_k + i B_k for all k < n from the half spectra of two real rows.
BASSO_VECTOR_CLONES
void merge_pair(const float* A, const float* B, int n, float* Z) {
  Z[0] = A[0] - B[1];
  Z[1] = A[1] + B[0];
  float* tail = Z + 2 * n;
  for (int k = 1; k <= (n - 1) / 2; ++k) {
    const float ar = A[2 * k], ai = A[2 * k + 1], br = B[2 * k], bi = B[2 * k + 1];
    Z[2 * k] = ar - bi;
    Z[2 * k + 1] = ai + br;
    tail[-2 * k] = ar + bi;  // Z_(n−k) = conj A_k + i conj B_k
    tail[1 - 2 * k] = br - ai;
  }
  if (n % 2 == 0 && n > 0) {
    const int k = n / 2;
    Z[2 * k] = A[2 * k] - B[2 * k + 1];
    Z[2 * k + 1] = A[2 * k + 1] + B[2 * k];
  }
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

// Per-thread scratch of one block: the packed rows and their FFT (kPairs × n complex), the
// rows' half spectra (kBlock × spectrum complex) and the block's output rows (kBlock × n).
struct BlockScratch {
  float* packed;
  float* transformed;
  float* half;
  float* staged;
};

// Splits [0, rows) into blocks of kBlock rows over the workers; body(first_row, count, scratch).
template <class Body>
void for_blocks(int rows, int n, int workers, const LengthPlans& plans, Body&& body) {
  const int blocks = (rows + kBlock - 1) / kBlock;
  parallel_rows(blocks, std::min(workers, blocks), [&](int b0, int b1, int) {
    const auto values = static_cast<std::size_t>(kPairs) * n;
    auto packed = fftw_array<fftwf_complex>(values);
    auto transformed = fftw_array<fftwf_complex>(values);
    auto half = fftw_array<fftwf_complex>(static_cast<std::size_t>(kBlock) * plans.spectrum);
    auto staged = fftw_array<float>(static_cast<std::size_t>(kBlock) * n);
    const BlockScratch scratch{&packed[0][0], &transformed[0][0], &half[0][0], staged.get()};
    for (int b = b0; b < b1; ++b) {
      const int first = b * kBlock;
      body(first, std::min(kBlock, rows - first), scratch);
    }
  });
}

}  // namespace

void dct2_rows(const float* in, float* out, int rows, int n, bool transpose, int workers) {
  const auto plans = plans_for(n);
  const LengthPlans& p = *plans;
  const auto row = [&](int r) { return in + static_cast<std::size_t>(r) * n; };
  for_blocks(rows, n, workers, p, [&](int first, int count, const BlockScratch& s) {
    for (int i = 0; i < kPairs; ++i) {  // rows past the end are zero
      float* z = s.packed + static_cast<std::size_t>(2 * i) * n;
      const int a = 2 * i, b = 2 * i + 1;
      if (a < count)
        reorder_pair(row(first + a), b < count ? row(first + b) : nullptr, n, z);
      else
        std::fill(z, z + 2 * n, 0.0f);
    }
    fftwf_execute_dft(p.forward, reinterpret_cast<fftwf_complex*>(s.packed),
                      reinterpret_cast<fftwf_complex*>(s.transformed));
    const auto spectrum = [&](int i) {
      return s.half + static_cast<std::size_t>(i) * 2 * p.spectrum;
    };
    for (int i = 0; 2 * i < count; ++i)
      split_pair(s.transformed + static_cast<std::size_t>(2 * i) * n, n, spectrum(2 * i),
                 spectrum(2 * i + 1));
    for (int i = 0; i < count; ++i)
      dct2_twiddle(spectrum(i), n, p.cos_t.data(), p.sin_t.data(),
                   s.staged + static_cast<std::size_t>(i) * n);
    store_block(s.staged, count, n, first, rows, transpose, out);
  });
}

void dct3_rows(const float* in, float* out, int rows, int n, bool transpose, int workers,
               const float* eigen_along, const float* eigen_across, float scale, SpectralCut band) {
  const auto plans = plans_for(n);
  const LengthPlans& p = *plans;
  for_blocks(rows, n, workers, p, [&](int first, int count, const BlockScratch& s) {
    const auto spectrum = [&](int i) {
      return s.half + static_cast<std::size_t>(i) * 2 * p.spectrum;
    };
    for (int i = 0; i < kBlock; ++i) {
      if (i >= count) {  // a zero row: its half spectrum is zero
        std::fill(spectrum(i), spectrum(i) + 2 * p.spectrum, 0.0f);
        continue;
      }
      const float* Y = in + static_cast<std::size_t>(first + i) * n;
      if (eigen_along != nullptr) {  // fused Poisson step: Y / eigenvalue, staged
        float* staged = s.staged + static_cast<std::size_t>(i) * n;
        std::memcpy(staged, Y, sizeof(float) * static_cast<std::size_t>(n));
        if (band.along != nullptr)
          divide_and_cut(staged, n, eigen_across[first + i], eigen_along, scale,
                         band.across[first + i], band.along, band.cut);
        else
          divide_by_eigenvalues(staged, n, eigen_across[first + i], eigen_along, scale);
        Y = staged;
      }
      dct3_twiddle(Y, n, p.cos_t.data(), p.sin_t.data(), spectrum(i));
    }
    for (int i = 0; 2 * i < count; ++i)
      merge_pair(spectrum(2 * i), spectrum(2 * i + 1), n,
                 s.packed + static_cast<std::size_t>(2 * i) * n);
    for (int i = (count + 1) / 2; i < kPairs; ++i)  // pairs past the end are zero
      std::fill(s.packed + static_cast<std::size_t>(2 * i) * n,
                s.packed + static_cast<std::size_t>(2 * i + 2) * n, 0.0f);
    fftwf_execute_dft(p.backward, reinterpret_cast<fftwf_complex*>(s.packed),
                      reinterpret_cast<fftwf_complex*>(s.transformed));
    for (int i = 0; 2 * i < count; ++i) {
      float* a = s.staged + static_cast<std::size_t>(2 * i) * n;
      unreorder_pair(s.transformed + static_cast<std::size_t>(2 * i) * n, n, a,
                     2 * i + 1 < count ? a + n : nullptr);
    }
    store_block(s.staged, count, n, first, rows, transpose, out);
  });
}

}  // namespace basso::detail

namespace basso {
void set_fft_planning(FftPlanning planning) { detail::planning_mode.store(planning); }
FftPlanning fft_planning() { return detail::planning_mode.load(); }
}  // namespace basso
