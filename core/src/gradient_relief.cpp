// The gradient-domain part of the bas relief (Wang 2011, ch. 3), fused for speed:
//   pass 1  mean |G| over the part, for α (eq. 3.3)
//   pass 2  G = forward differences (eq. 3.1–3.2), [depth mode: silhouette edges → 0], noise
//           guard, Fattal attenuation G' = G·(α/|G|)(|G|/α)^β (eq. 3.4; with the knee, the factor
//           is capped at 1 below α), noise floor G'·|G|²/(|G|² + ν²), masked-out edges → 0
//   pass 3  per row: separable Gaussian of G' (σ px), unsharp mask G'' = G' + λ(G' − blur G')
//           (eq. 3.5–3.6), masked-out edges → 0, div G'' (the adjoint of the forward differences)
//   then    the exact DCT Poisson solve ∇²Ir = div G'' (eq. 3.7)
// The plain one-step-at-a-time version of the same maths is in tests/core/bas_relief_fixtures.h
// (the reference the fused code is checked against) and, with OpenCV, in
// tests/bench/relief_pipeline.cpp.

#include "gradient_relief.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <vector>

#include "fast_math.h"
#include "parallel_rows.h"

namespace basso::detail {
namespace {

using std::size_t;

// Everything a pass needs about the grid and the options.
struct Grid {
  const float* values;
  const std::uint8_t* mask;  // null = all part
  int rows;
  int cols;
  float sign;           // −1 when inverted (h = 1 − I has gradient −∇I)
  float silhouette;     // depth mode: edges with |ΔI| above this are silhouettes; else +inf
  float noise_squared;  // |G|² below this → G = 0 (noise guard)
  const float* row(int r) const { return values + static_cast<size_t>(r) * cols; }
  const std::uint8_t* mask_row(int r) const {
    return mask ? mask + static_cast<size_t>(r) * cols : nullptr;
  }
};

// Edges touching the background carry no gradient: gx(r,c) needs samples c and c+1 in the part,
// gy(r,c) needs rows r and r+1.
void zero_masked_edges(const Grid& g, int r, float* gx, float* gy) {
  const std::uint8_t* m = g.mask_row(r);
  const int last = g.cols - 1;
  for (int c = 0; c < last; ++c) gx[c] = ((m[c] != 0) & (m[c + 1] != 0)) != 0 ? gx[c] : 0.0f;
  if (r + 1 < g.rows) {
    const std::uint8_t* mb = g.mask_row(r + 1);
    for (int c = 0; c < g.cols; ++c) gy[c] = ((m[c] != 0) & (mb[c] != 0)) != 0 ? gy[c] : 0.0f;
  }
}

// Forward differences of one row (eq. 3.1–3.2); `below` is null on the last row. An edge leaving
// the grid is 0, a silhouette edge (|Δ| above the threshold; Weyrich et al. 2007) is 0, and a
// gradient weaker than the noise guard is 0 in both components.
BASSO_VECTOR_CLONES
void difference_row(const float* here, const float* below, int cols, float sign, float silhouette,
                    float noise_squared, float* gx, float* gy) {
  const int last = cols - 1;
  for (int c = 0; c < last; ++c) gx[c] = sign * (here[c + 1] - here[c]);
  gx[last] = 0.0f;
  if (below != nullptr) {
    for (int c = 0; c < cols; ++c) gy[c] = sign * (below[c] - here[c]);
  } else {
    for (int c = 0; c < cols; ++c) gy[c] = 0.0f;
  }
  for (int c = 0; c < cols; ++c) {
    const float dx = std::fabs(gx[c]) > silhouette ? 0.0f : gx[c];
    const float dy = std::fabs(gy[c]) > silhouette ? 0.0f : gy[c];
    const bool weak = dx * dx + dy * dy < noise_squared;
    gx[c] = weak ? 0.0f : dx;
    gy[c] = weak ? 0.0f : dy;
  }
}

// Gradients of row r with every edge rule, mask included.
void row_gradients(const Grid& g, int r, float* gx, float* gy) {
  difference_row(g.row(r), r + 1 < g.rows ? g.row(r + 1) : nullptr, g.cols, g.sign, g.silhouette,
                 g.noise_squared, gx, gy);
  if (g.mask != nullptr) zero_masked_edges(g, r, gx, gy);
}

BASSO_VECTOR_CLONES
float magnitude_sum_row(const float* gx, const float* gy, int cols) {
  return lane_sum(0, cols, [gx, gy](int c) { return std::sqrt(gx[c] * gx[c] + gy[c] * gy[c]); });
}

// Pass 1: mean |G| over the part's samples (the base of α, eq. 3.3).
// Rows stop early once `cancel` is cancelled (the caller then discards the result).
double mean_gradient_magnitude(const Grid& g, int workers, const CancelToken& cancel) {
  std::vector<double> sums(static_cast<size_t>(workers), 0.0);
  std::vector<long long> counts(static_cast<size_t>(workers), 0);
  parallel_rows(g.rows, workers, [&](int r0, int r1, int w) {
    std::vector<float> gx(static_cast<size_t>(g.cols)), gy(static_cast<size_t>(g.cols));
    double sum = 0.0;
    long long count = 0;
    for (int r = r0; r < r1 && !cancel.cancelled(); ++r) {
      row_gradients(g, r, gx.data(), gy.data());
      sum += magnitude_sum_row(gx.data(), gy.data(), g.cols);
      if (g.mask == nullptr) {
        count += g.cols;
      } else {
        const std::uint8_t* m = g.mask_row(r);
        for (int c = 0; c < g.cols; ++c) count += m[c] != 0;
      }
    }
    sums[static_cast<size_t>(w)] = sum;
    counts[static_cast<size_t>(w)] = count;
  });
  double sum = 0.0;
  long long count = 0;
  for (int w = 0; w < workers; ++w) {
    sum += sums[static_cast<size_t>(w)];
    count += counts[static_cast<size_t>(w)];
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

// G' = G·(α/|G|)(|G|/α)^β = G·2^(((β−1)/2)·(log2|G|² − log2 α²)) for one row (Fattal et al.
// 2002; eq. 3.4), in logs so that no α, however small, overflows. Zero gradients (flat, masked,
// silhouette or below the noise guard) stay exactly 0; the others have |G|² ≥ noise² > 0, a
// normal float, as fast_log2 needs.
// `knee` is log2 α² when weak gradients are not boosted (the knee: the factor is
// capped at 1), else −∞. noise_sq = ν² of the noise floor (0 = off).
BASSO_VECTOR_CLONES
void attenuate_row(float* gx, float* gy, int cols, float log2_alpha_sq, float half_exponent,
                   float knee, float noise_sq) {
  for (int c = 0; c < cols; ++c) {
    const float mag_sq = gx[c] * gx[c] + gy[c] * gy[c];
    const float safe_sq = mag_sq > 0.0f ? mag_sq : 1.0f;
    const float log2_mag_sq = detail::max_value(fast_log2(safe_sq), knee);
    const float factor =
        fast_exp2(half_exponent * (log2_mag_sq - log2_alpha_sq)) * (safe_sq / (safe_sq + noise_sq));
    gx[c] *= factor;
    gy[c] *= factor;
  }
}

// Pass 2: attenuated gradients G' of the whole field (rows stop early once cancelled).
void attenuated_gradients(const Grid& g, double alpha, const BasReliefOptions& o,
                          double noise_floor, int workers, const CancelToken& cancel, float* out_x,
                          float* out_y) {
  const auto log2_alpha_sq = static_cast<float>(2.0 * std::log2(alpha));
  const auto half_exponent = static_cast<float>((o.beta - 1.0) / 2.0);
  const float knee =
      o.boost_weak_gradients ? -std::numeric_limits<float>::infinity() : log2_alpha_sq;
  const auto noise_sq = static_cast<float>(noise_floor * noise_floor);
  parallel_rows(g.rows, workers, [&](int r0, int r1, int) {
    for (int r = r0; r < r1 && !cancel.cancelled(); ++r) {
      float* gx = out_x + static_cast<size_t>(r) * g.cols;
      float* gy = out_y + static_cast<size_t>(r) * g.cols;
      row_gradients(g, r, gx, gy);
      attenuate_row(gx, gy, g.cols, log2_alpha_sq, half_exponent, knee, noise_sq);
    }
  });
}

// Reflect-101 border (…, 2, 1, | 0, 1, 2, …, n−1, | n−2, …), the OpenCV default, for any n ≥ 1.
int reflect101(int i, int n) {
  if (n == 1) return 0;
  const int period = 2 * (n - 1);
  i %= period;
  if (i < 0) i += period;
  return i < n ? i : period - i;
}

std::vector<float> gaussian_kernel(double sigma_px) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_px)));
  std::vector<float> weights(static_cast<size_t>(2 * radius + 1));
  double total = 0.0;
  for (int k = -radius; k <= radius; ++k) total += std::exp(-0.5 * k * k / (sigma_px * sigma_px));
  for (int k = -radius; k <= radius; ++k)
    weights[static_cast<size_t>(k + radius)] =
        static_cast<float>(std::exp(-0.5 * k * k / (sigma_px * sigma_px)) / total);
  return weights;
}

// The tap sums below run over blocks of kTapBlock columns whose partial sums stay in registers
// while every tap is added (explicit vectors: GCC 12 turns the plain loops into scalar code),
// instead of a load and a store of `out` per tap. Each sum adds the taps in the same order as a
// tap-by-tap loop, so the results are the same bit for bit.
using Floats = float __attribute__((vector_size(32)));  // 8 floats
constexpr int kLanesPerVector = 8, kVectors = 4, kTapBlock = kLanesPerVector * kVectors;

// An unaligned load (by reference: a vector returned by value would change the ABI of the
// clone compiled without AVX).
void load(Floats& v, const float* p) { std::memcpy(&v, p, sizeof v); }

// out = Σ_k w_k · source_rows[k] (the vertical half of the separable Gaussian; taps rows
// already reflected at the borders).
BASSO_VECTOR_CLONES
void weighted_rows(const float* const* source_rows, const float* weights, int taps, int cols,
                   float* out) {
  int c0 = 0;
  for (; c0 + kTapBlock <= cols; c0 += kTapBlock) {
    Floats sum[kVectors], x;  // 0 + w·x = w·x exactly, so the first tap starts the sums
    for (int v = 0; v < kVectors; ++v) {
      load(x, source_rows[0] + c0 + v * kLanesPerVector);
      sum[v] = weights[0] * x;
    }
    for (int k = 1; k < taps; ++k)
      for (int v = 0; v < kVectors; ++v) {
        load(x, source_rows[k] + c0 + v * kLanesPerVector);
        sum[v] += weights[k] * x;
      }
    std::memcpy(out + c0, sum, sizeof sum);
  }
  for (int c = c0; c < cols; ++c) out[c] = 0.0f;
  for (int k = 0; k < taps; ++k) {
    const float w = weights[k];
    const float* src = source_rows[k];
    for (int c = c0; c < cols; ++c) out[c] += w * src[c];
  }
}

// out = (1+λ)·here − λ·Σ_k w_k padded[c+k]: the horizontal half of the blur and the unsharp
// mask G'' = G' + λ(G' − blur G') (eq. 3.5–3.6) in one go. padded holds the vertically blurred
// row with `taps/2` reflected samples either side.
BASSO_VECTOR_CLONES
void unsharp_row(const float* here, const float* padded, const float* weights, int taps, int cols,
                 float lambda, float* out) {
  int c0 = 0;
  for (; c0 + kTapBlock <= cols; c0 += kTapBlock) {
    Floats sum[kVectors], x;
    for (int v = 0; v < kVectors; ++v) {
      load(x, here + c0 + v * kLanesPerVector);
      sum[v] = (1.0f + lambda) * x;
    }
    for (int k = 0; k < taps; ++k) {
      const float w = lambda * weights[k];
      for (int v = 0; v < kVectors; ++v) {
        load(x, padded + c0 + k + v * kLanesPerVector);
        sum[v] -= w * x;
      }
    }
    std::memcpy(out + c0, sum, sizeof sum);
  }
  for (int c = c0; c < cols; ++c) out[c] = (1.0f + lambda) * here[c];
  for (int k = 0; k < taps; ++k) {
    const float w = lambda * weights[k];
    const float* src = padded + k;
    for (int c = c0; c < cols; ++c) out[c] -= w * src[c];
  }
}

// d = div G'' for one row: G''x(c) − G''x(c−1) + G''y(r) − G''y(r−1) (see basso/core/poisson.h;
// sx's last entry and, on the first and last rows, py / sy are already 0).
BASSO_VECTOR_CLONES
void divergence_row(const float* sx, const float* sy, const float* py, int cols, float* d) {
  d[0] = sx[0] + sy[0] - py[0];
  for (int c = 1; c < cols; ++c) d[c] = sx[c] - sx[c - 1] + sy[c] - py[c];
}

// Per-thread row buffers for pass 3.
struct RowScratch {
  std::vector<float> vertical, padded, sharp_x, sharp_y, previous_y;
  std::vector<int> pad_index;          // padded position → source column (reflect-101)
  std::vector<const float*> tap_rows;  // source rows of the vertical taps
  RowScratch(int cols, int radius)
      : vertical(static_cast<size_t>(cols)),
        padded(static_cast<size_t>(cols + 2 * radius)),
        sharp_x(static_cast<size_t>(cols)),
        sharp_y(static_cast<size_t>(cols)),
        previous_y(static_cast<size_t>(cols), 0.0f),
        pad_index(static_cast<size_t>(cols + 2 * radius)),
        tap_rows(static_cast<size_t>(2 * radius + 1)) {
    for (int p = 0; p < cols + 2 * radius; ++p)
      pad_index[static_cast<size_t>(p)] = reflect101(p - radius, cols);
  }
};

// Unsharp-masked component (G'x or G'y field) of row r.
void sharpen_row(const float* field, int rows, int cols, int r, const std::vector<float>& weights,
                 float lambda, RowScratch& s, float* out) {
  const int taps = static_cast<int>(weights.size());
  const int radius = taps / 2;
  for (int k = 0; k < taps; ++k)
    s.tap_rows[static_cast<size_t>(k)] =
        field + static_cast<size_t>(reflect101(r + k - radius, rows)) * cols;
  weighted_rows(s.tap_rows.data(), weights.data(), taps, cols, s.vertical.data());
  const int padded_size = cols + 2 * radius;
  for (int p = 0; p < padded_size; ++p) s.padded[p] = s.vertical[s.pad_index[p]];
  unsharp_row(field + static_cast<size_t>(r) * cols, s.padded.data(), weights.data(), taps, cols,
              lambda, out);
}

// G''x and G''y of row r with the edge rules (no edge past the grid, none into the background).
void sharp_gradients_row(const Grid& g, const float* gx, const float* gy, int r,
                         const std::vector<float>& weights, float lambda, RowScratch& s,
                         float* out_x, float* out_y) {
  sharpen_row(gx, g.rows, g.cols, r, weights, lambda, s, out_x);
  sharpen_row(gy, g.rows, g.cols, r, weights, lambda, s, out_y);
  out_x[g.cols - 1] = 0.0f;
  if (r == g.rows - 1) std::fill(out_y, out_y + g.cols, 0.0f);
  if (g.mask != nullptr) zero_masked_edges(g, r, out_x, out_y);
}

// Pass 3: div G'' into `out`, one row at a time (each band first redoes the row above it; rows
// stop early once cancelled).
void sharpened_divergence(const Grid& g, const float* gx, const float* gy, double sigma_px,
                          double lambda, int workers, const CancelToken& cancel, float* out) {
  const std::vector<float> weights = gaussian_kernel(sigma_px);
  const int radius = static_cast<int>(weights.size() / 2);
  const auto lam = static_cast<float>(lambda);
  parallel_rows(g.rows, workers, [&](int r0, int r1, int) {
    RowScratch s(g.cols, radius);
    if (r0 > 0)
      sharp_gradients_row(g, gx, gy, r0 - 1, weights, lam, s, s.sharp_x.data(),
                          s.previous_y.data());
    for (int r = r0; r < r1 && !cancel.cancelled(); ++r) {
      sharp_gradients_row(g, gx, gy, r, weights, lam, s, s.sharp_x.data(), s.sharp_y.data());
      divergence_row(s.sharp_x.data(), s.sharp_y.data(), s.previous_y.data(), g.cols,
                     out + static_cast<size_t>(r) * g.cols);
      std::swap(s.sharp_y, s.previous_y);
    }
  });
}

}  // namespace

bool gradient_domain_relief(const float* values, const std::uint8_t* mask, int rows, int cols,
                            const BasReliefOptions& o, double noise_floor, int workers,
                            float* out) {
  const CancelToken& cancel = o.cancel;
  const Grid grid{values, mask, rows, cols, o.invert ? -1.0f : 1.0f,
                  o.mode == ReliefMode::depth ? static_cast<float>(o.silhouette_threshold)
                                              : std::numeric_limits<float>::infinity(),
                  // floored at a normal float, as fast_log2 needs
                  std::max(static_cast<float>(o.noise_threshold * o.noise_threshold), 1e-36f)};
  const double alpha = o.alpha_ratio * mean_gradient_magnitude(grid, workers, cancel);  // eq. 3.3
  if (cancel.cancelled()) return false;
  if (!(alpha > 0.0)) {  // no gradient left anywhere: the relief is flat
    std::fill(out, out + static_cast<size_t>(rows) * static_cast<size_t>(cols), 0.0f);
    return true;
  }
  const size_t samples = static_cast<size_t>(rows) * static_cast<size_t>(cols);
  {
    Scratch gx(samples), gy(samples);  // back to the pool before the solve, which reuses one
    attenuated_gradients(grid, alpha, o, noise_floor, workers, cancel, gx.data(), gy.data());
    if (cancel.cancelled()) return false;
    sharpened_divergence(grid, gx.data(), gy.data(), o.sigma_px, o.lambda, workers, cancel, out);
    if (cancel.cancelled()) return false;
  }
  return solve_poisson_in_place(out, rows, cols, workers, cancel, o.base_sigma_px,
                                o.base_gain);  // eq. 3.7
}

}  // namespace basso::detail
