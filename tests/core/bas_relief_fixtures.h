#pragma once
// Test fixtures for the bas relief: synthetic scenes, the detail-energy measure, and a plain
// one-step-at-a-time reference of Wang 2011 ch. 3 (std::pow, full-size intermediates, the public
// Poisson solver) that the fused production pipeline is checked against.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "basso/core/bas_relief.h"
#include "basso/core/poisson.h"

namespace basso::testing_fixtures {

// A depth-map-like scene in [0, 1]: optional raised block (rows and cols from 1/5 to 4/5, height
// 0.6 above the ground 0: its walls are a depth jump), a smooth cos² dome and a grid of small
// Gaussian bumps (amplitude 0.006, σ 1.5 px, every 10 px) over the middle.
inline GrayImage dome_with_bumps(int rows, int cols, bool with_block) {
  GrayImage image(rows, cols, 0.0f);
  const double dome_radius = (with_block ? 0.3 : 0.45) * std::min(rows, cols);
  const double dome_height = with_block ? 0.3 : 0.9;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const bool on_block = r >= rows / 5 && r < 4 * rows / 5 && c >= cols / 5 && c < 4 * cols / 5;
      double v = with_block && on_block ? 0.6 : 0.0;
      const double d = std::hypot(r - rows / 2.0, c - cols / 2.0);
      if (d < dome_radius)
        v += dome_height * std::pow(std::cos(std::numbers::pi / 2 * d / dome_radius), 2);
      if (!with_block || on_block) {
        const double br = std::remainder(r, 10.0), bc = std::remainder(c, 10.0);
        v += 0.006 * std::exp(-(br * br + bc * bc) / (2 * 1.5 * 1.5));
      }
      image.at(r, c) = static_cast<float>(v);
    }
  return image;
}

inline int reflect101(int i, int n) {
  if (n == 1) return 0;
  const int period = 2 * (n - 1);
  i %= period;
  if (i < 0) i += period;
  return i < n ? i : period - i;
}

// Separable Gaussian (radius ⌈3σ⌉, reflect-101 border), straight from the definition, in double.
inline std::vector<double> gaussian_blur(const std::vector<double>& f, int rows, int cols,
                                         double sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<double> w;
  double total = 0;
  for (int k = -radius; k <= radius; ++k) total += std::exp(-0.5 * k * k / (sigma * sigma));
  for (int k = -radius; k <= radius; ++k)
    w.push_back(std::exp(-0.5 * k * k / (sigma * sigma)) / total);
  std::vector<double> vertical(f.size(), 0.0), out(f.size(), 0.0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      for (int k = -radius; k <= radius; ++k)
        vertical[std::size_t(r) * cols + c] +=
            w[k + radius] * f[std::size_t(reflect101(r + k, rows)) * cols + c];
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      for (int k = -radius; k <= radius; ++k)
        out[std::size_t(r) * cols + c] +=
            w[k + radius] * vertical[std::size_t(r) * cols + reflect101(c + k, cols)];
  return out;
}

// Fine-detail energy: std of h − blur_σ(h) over the samples at least `margin` from the border,
// h normalised to its own range [0, 1] first.
inline double detail_energy(const Heightfield& field, int margin, double sigma) {
  const auto [lo, hi] = std::minmax_element(field.heights.begin(), field.heights.end());
  const double span = std::max(1e-30, double(*hi) - *lo);
  std::vector<double> h(field.heights.size());
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = (field.heights[i] - *lo) / span;
  const std::vector<double> low = gaussian_blur(h, field.rows, field.cols, sigma);
  double sum = 0, sum_sq = 0;
  long n = 0;
  for (int r = margin; r < field.rows - margin; ++r)
    for (int c = margin; c < field.cols - margin; ++c) {
      const double d = h[std::size_t(r) * field.cols + c] - low[std::size_t(r) * field.cols + c];
      sum += d;
      sum_sq += d * d;
      ++n;
    }
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum_sq / n - mean * mean));
}

// Wang 2011 ch. 3, one plain step at a time (no bilateral).
inline std::vector<float> reference_relief(const GrayImage& image, const BasReliefOptions& o) {
  const int rows = image.rows, cols = image.cols;
  const std::size_t n = image.size();
  const double sign = o.invert ? -1.0 : 1.0;
  auto in = [&](std::size_t i) { return image.mask.empty() || image.mask[i] != 0; };
  std::vector<double> u(n, 0.0);
  double gamma = o.gamma;
  if (o.mode == ReliefMode::linear) {
    for (std::size_t i = 0; i < n; ++i) u[i] = sign * image.values[i];
    gamma = 1.0;
  } else {
    // eq. 3.1–3.2, edge rules, silhouettes (depth mode), noise guard
    std::vector<double> gx(n, 0.0), gy(n, 0.0);
    const double silhouette = o.mode == ReliefMode::depth ? o.silhouette_threshold : INFINITY;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const std::size_t i = std::size_t(r) * cols + c;
        if (c + 1 < cols && in(i) && in(i + 1))
          gx[i] = sign * (image.values[i + 1] - image.values[i]);
        if (r + 1 < rows && in(i) && in(i + cols))
          gy[i] = sign * (image.values[i + cols] - image.values[i]);
        if (std::abs(gx[i]) > silhouette) gx[i] = 0;
        if (std::abs(gy[i]) > silhouette) gy[i] = 0;
        if (std::hypot(gx[i], gy[i]) < o.noise_threshold) gx[i] = gy[i] = 0;
      }
    // eq. 3.3–3.4
    double total = 0;
    long count = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (in(i)) total += std::hypot(gx[i], gy[i]), ++count;
    const double alpha = o.alpha_ratio * total / count;
    if (alpha > 0) {
      for (std::size_t i = 0; i < n; ++i) {
        const double mag = std::hypot(gx[i], gy[i]);
        if (mag == 0) continue;
        const double factor = (alpha / mag) * std::pow(mag / alpha, o.beta);
        gx[i] *= factor;
        gy[i] *= factor;
      }
      // eq. 3.5–3.6, then the edge rules again
      const std::vector<double> bx = gaussian_blur(gx, rows, cols, o.sigma_px);
      const std::vector<double> by = gaussian_blur(gy, rows, cols, o.sigma_px);
      GradientField g{rows, cols, std::vector<float>(n), std::vector<float>(n)};
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
          const std::size_t i = std::size_t(r) * cols + c;
          g.gx[i] = float(gx[i] + o.lambda * (gx[i] - bx[i]));
          g.gy[i] = float(gy[i] + o.lambda * (gy[i] - by[i]));
          if (c + 1 < cols && !(in(i) && in(i + 1))) g.gx[i] = 0;
          if (r + 1 < rows && !(in(i) && in(i + cols))) g.gy[i] = 0;
        }
      // eq. 3.7
      const std::vector<float> solved = *solve_poisson_neumann(rows, cols, *divergence(g));
      u.assign(solved.begin(), solved.end());
    }
  }
  // normalise, eq. 3.8, scale; background at −depth
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < n; ++i)
    if (in(i)) lo = std::min(lo, u[i]), hi = std::max(hi, u[i]);
  std::vector<float> z(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double h = hi > lo ? std::pow((u[i] - lo) / (hi - lo), 1.0 / gamma) : 1.0;
    z[i] = in(i) ? float(o.depth_mm * (h - 1.0)) : float(-o.depth_mm);
  }
  return z;
}

}  // namespace basso::testing_fixtures
