#pragma once
// Private: batched 1-D DCT-II / DCT-III along the rows of a row-major array, each computed with
// an FFT of the same length (Makhoul 1980, "A fast cosine transform in one and two dimensions",
// IEEE TASSP 28(1)), two real rows per complex FFT, on blocks of rows small enough to stay in
// cache, split over worker threads. Used twice per direction (rows, then the transposed columns)
// for the 2-D DCT of the Poisson solver: FFTW's own 2-D REDFT10 is several times slower
// (docs/performance.md).

namespace basso::detail {

// DCT-II of each of `rows` rows of length n, FFTW's REDFT10 convention:
//   Y_k = 2 Σ_j x_j cos(π k (2j + 1) / (2n)).
// out may equal in when !transpose; with transpose, out (n × rows) gets Y of row r in column r.
void dct2_rows(const float* in, float* out, int rows, int n, bool transpose, int workers);

// A separable factor of the fused Poisson step (dct3_rows): 1 − cut·along[k]·across[r], e.g. a
// heat-kernel low-pass exp(τμ_k)·exp(τμ_r) whose share `cut` of the signal is removed.
struct SpectralCut {
  const float* along = nullptr;   // length n, or null = no factor
  const float* across = nullptr;  // length rows
  float cut = 0.0f;
};

// The inverse of dct2_rows times n: x_j·n from Y (so dct3_rows(dct2_rows(x)) = n·x). When
// `eigen_along` (length n) and `eigen_across` (length rows) are given, Y(r, k) is first multiplied
// by scale / (eigen_across[r] + eigen_along[k]) (0 where that sum is 0) — the Poisson solver's
// division by the Laplacian's eigenvalues, fused into this pass — and by the factor of `band`
// when it has one.
void dct3_rows(const float* in, float* out, int rows, int n, bool transpose, int workers,
               const float* eigen_along = nullptr, const float* eigen_across = nullptr,
               float scale = 1.0f, SpectralCut band = {});

}  // namespace basso::detail
