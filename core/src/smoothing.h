#pragma once
// Private: pre-smoothing for make_bas_relief and the noise estimate of its noise floor.
//
// bilateral_filter: the edge-preserving bilateral filter (Tomasi & Manduchi 1998) used as the
// optional pre-smoothing of make_bas_relief: out(p) = Σ_q w_s(p−q) w_r(I(q)−I(p)) I(q) / Σ_q w_s
// w_r, over a disc of radius round(1.5 σ_s) (as OpenCV's bilateralFilter with d = −1), Gaussian
// spatial and range weights, borders mirrored reflect-101.

#include <cstddef>
#include <cstdint>

namespace basso::detail {

// `values` and `out` are rows × cols, distinct. Work split over `workers` threads by rows.
void bilateral_filter(const float* values, int rows, int cols, double sigma_space_px,
                      double sigma_gray, int workers, float* out);

// The separable approximation of the same bilateral filter (Pham & van Vliet, "Separable
// bilateral filtering for fast video preprocessing", ICME 2005): the 1-D filter along x, then
// along y on that result, radius round(1.5 σ) each way — 2(2r + 1) taps instead of ~πr².
void separable_bilateral_filter(const float* values, int rows, int cols, double sigma_space_px,
                                double sigma_gray, int workers, float* out);

// Separable Gaussian blur of σ pixels (radius ⌈3σ⌉, reflect-101 borders), `out` distinct.
void gaussian_blur(const float* values, int rows, int cols, double sigma_px, int workers,
                   float* out);

// Standard deviation of white noise in `values`, by Immerkær's estimator ("Fast noise variance
// estimation", CVIU 64(2), 1996, eq. 3): σ = √(π/2) / (6 (W−2)(H−2)) · Σ |I ∗ N| over the
// interior, N = [1 −2 1; −2 4 −2; 1 −2 1]. Samples with mask 0 (or next to one) are skipped.
// 0 for pictures under 3 × 3.
double noise_sigma(const float* values, const std::uint8_t* mask, int rows, int cols);

}  // namespace basso::detail
