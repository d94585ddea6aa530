// DCT Poisson solver with Neumann boundaries (basso/core/poisson.h) and its gradient/divergence
// pair. The Neumann Laplacian L = −DᵀD of forward differences is diagonalised by the DCT-II:
// its eigenvalues are (2cos(πk/rows) − 2) + (2cos(πl/cols) − 2) for basis cos(πk(2r+1)/(2 rows))
// · cos(πl(2c+1)/(2 cols)). So u = DCT⁻¹(DCT(div) / eigenvalue), with the (0,0) (constant) term
// dropped — an exact solve, O(n log n). The DCTs are Makhoul's real-FFT form on blocks of rows
// (dct_rows.h), each direction as a pass along rows that writes its result transposed.

#include "basso/core/poisson.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dct_poisson.h"
#include "dct_rows.h"
#include "parallel_rows.h"

namespace basso {
namespace detail {

namespace {

// 2cos(πk/n) − 2, k < n: the eigenvalues of the 1-D Neumann Laplacian for the DCT-II basis.
std::vector<float> laplacian_eigenvalues(int n) {
  std::vector<float> eigen(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    eigen[static_cast<std::size_t>(k)] =
        static_cast<float>(2.0 * std::cos(std::numbers::pi * k / n) - 2.0);
  return eigen;
}

// exp((σ²/2)·μ_k): the 1-D heat kernel of variance σ² in the DCT-II basis.
std::vector<float> heat_kernel(const std::vector<float>& eigen, double sigma) {
  std::vector<float> h(eigen.size());
  for (std::size_t k = 0; k < eigen.size(); ++k)
    h[k] = static_cast<float>(std::exp(0.5 * sigma * sigma * eigen[k]));
  return h;
}

}  // namespace

bool solve_poisson_in_place(float* data, int rows, int cols, int threads, const CancelToken& cancel,
                            double base_sigma_px, double base_gain) {
  const std::vector<float> eigen_row = laplacian_eigenvalues(rows);
  const std::vector<float> eigen_col = laplacian_eigenvalues(cols);
  Scratch transposed(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  float* a = data;               // rows × cols
  float* t = transposed.data();  // cols × rows
  const int workers = std::max(1, threads);
  if (cancel.cancelled()) return false;
  dct2_rows(a, t, rows, cols, /*transpose=*/true, workers);  // along x, into t[l][r]
  if (cancel.cancelled()) return false;
  dct2_rows(t, t, cols, rows, /*transpose=*/false, workers);  // along y: t[l][k] = DCT(div)
  if (cancel.cancelled()) return false;
  // ÷ eigenvalue (the constant mode (0,0) → 0, so the mean of u is 0), inverse along y into
  // a[r][l], then inverse along x. dct3∘dct2 = n per dimension, hence the 1/(rows·cols).
  const float scale = 1.0f / (static_cast<float>(rows) * static_cast<float>(cols));
  std::vector<float> base_row, base_col;
  SpectralCut band;
  if (base_gain < 1.0 && base_sigma_px > 0.0) {
    base_row = heat_kernel(eigen_row, base_sigma_px);
    base_col = heat_kernel(eigen_col, base_sigma_px);
    band = {base_row.data(), base_col.data(), static_cast<float>(1.0 - base_gain)};
  }
  dct3_rows(t, a, cols, rows, /*transpose=*/true, workers, eigen_row.data(), eigen_col.data(),
            scale, band);
  if (cancel.cancelled()) return false;
  dct3_rows(a, a, rows, cols, /*transpose=*/false, workers);
  return true;
}

}  // namespace detail

namespace {

std::unexpected<Error> size_error(const std::string& what, int rows, int cols) {
  auto e = fail(ErrorCode::invalid_argument,
                what + " for a " + std::to_string(rows) + " x " + std::to_string(cols) + " grid");
  e.error().field = "divergence";
  return e;
}

bool grid_ok(int rows, int cols, std::size_t size) {
  return rows >= 1 && cols >= 1 &&
         size == static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
}

}  // namespace

Result<GradientField> forward_gradient(int rows, int cols, std::span<const float> u) {
  if (!grid_ok(rows, cols, u.size()))
    return size_error(std::to_string(u.size()) + " samples given", rows, cols);
  GradientField g{rows, cols, std::vector<float>(u.size(), 0.0f),
                  std::vector<float>(u.size(), 0.0f)};
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      if (c + 1 < cols) g.gx[i] = u[i + 1] - u[i];     // Wang 2011, eq. 3.1
      if (r + 1 < rows) g.gy[i] = u[i + cols] - u[i];  // Wang 2011, eq. 3.2
    }
  }
  return g;
}

Result<std::vector<float>> divergence(const GradientField& g) {
  const int rows = g.rows, cols = g.cols;
  if (!grid_ok(rows, cols, g.gx.size()) || g.gy.size() != g.gx.size())
    return size_error("gradient components of " + std::to_string(g.gx.size()) + " and " +
                          std::to_string(g.gy.size()) + " samples",
                      rows, cols);
  std::vector<float> div(g.gx.size(), 0.0f);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      float d = 0.0f;
      if (c + 1 < cols) d += g.gx[i];
      if (c > 0) d -= g.gx[i - 1];
      if (r + 1 < rows) d += g.gy[i];
      if (r > 0) d -= g.gy[i - cols];
      div[i] = d;
    }
  }
  return div;
}

Result<std::vector<float>> solve_poisson_neumann(int rows, int cols,
                                                 std::span<const float> divergence,
                                                 const PoissonOptions& options) {
  if (!grid_ok(rows, cols, divergence.size()))
    return size_error(std::to_string(divergence.size()) + " samples given", rows, cols);
  if (options.threads < 0 || options.threads > 256) {
    auto e = fail(ErrorCode::invalid_argument,
                  "threads is " + std::to_string(options.threads) + ", must be in [0, 256]");
    e.error().field = "threads";
    return e;
  }
  if (!std::all_of(divergence.begin(), divergence.end(), [](float v) { return std::isfinite(v); }))
    return size_error("non-finite divergence values", rows, cols);
  std::vector<float> u(divergence.begin(), divergence.end());
  const int threads = detail::worker_count(options.threads, rows, divergence.size());
  if (!detail::solve_poisson_in_place(u.data(), rows, cols, threads, options.cancel))
    return fail(ErrorCode::cancelled, "Poisson solve cancelled");
  return u;
}

}  // namespace basso
