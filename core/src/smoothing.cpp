// Pre-smoothing and the noise estimate (see smoothing.h). Bilateral filter: per row, the disc's
// taps are visited one offset at a time over a reflect-101 padded copy of the neighbouring rows, so
// that the inner loop runs along memory and vectorises; the range weight is exp2 of a scaled square
// (fast_exp2).
#include "smoothing.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "dct_poisson.h"
#include "fast_math.h"
#include "parallel_rows.h"

namespace basso::detail {
namespace {

int reflect101(int i, int n) {
  if (n == 1) return 0;
  const int period = 2 * (n - 1);
  i %= period;
  if (i < 0) i += period;
  return i < n ? i : period - i;
}

// acc += w_s · w_r · v and norm += w_s · w_r for one tap offset along a row.
BASSO_VECTOR_CLONES
void accumulate_tap(const float* centre, const float* shifted, int cols, float spatial,
                    float range_scale, float* acc, float* norm) {
  for (int c = 0; c < cols; ++c) {
    const float d = shifted[c] - centre[c];
    const float w = spatial * fast_exp2(range_scale * d * d);
    acc[c] += w * shifted[c];
    norm[c] += w;
  }
}

}  // namespace

void separable_bilateral_filter(const float* values, int rows, int cols, double sigma_space_px,
                                double sigma_gray, int workers, float* out) {
  const int radius = std::max(1, static_cast<int>(std::lround(1.5 * sigma_space_px)));
  const float range_scale =
      static_cast<float>(-1.0 / (2.0 * sigma_gray * sigma_gray) / std::log(2.0));
  std::vector<float> spatial(static_cast<std::size_t>(2 * radius + 1));
  for (int k = -radius; k <= radius; ++k)
    spatial[static_cast<std::size_t>(k + radius)] =
        static_cast<float>(std::exp(-k * k / (2.0 * sigma_space_px * sigma_space_px)));
  Scratch across(static_cast<std::size_t>(rows) * cols);  // after the pass along x
  parallel_rows(rows, workers, [&](int r0, int r1, int) {
    std::vector<float> padded(static_cast<std::size_t>(cols + 2 * radius));
    std::vector<float> acc(static_cast<std::size_t>(cols)), norm(static_cast<std::size_t>(cols));
    for (int r = r0; r < r1; ++r) {
      const float* row = values + static_cast<std::size_t>(r) * cols;
      for (int p = 0; p < cols + 2 * radius; ++p) padded[p] = row[reflect101(p - radius, cols)];
      std::fill(acc.begin(), acc.end(), 0.0f);
      std::fill(norm.begin(), norm.end(), 0.0f);
      for (int k = 0; k <= 2 * radius; ++k)
        accumulate_tap(row, padded.data() + k, cols, spatial[k], range_scale, acc.data(),
                       norm.data());
      float* dst = across.data() + static_cast<std::size_t>(r) * cols;
      for (int c = 0; c < cols; ++c) dst[c] = acc[c] / norm[c];
    }
  });
  parallel_rows(rows, workers, [&](int r0, int r1, int) {
    std::vector<float> acc(static_cast<std::size_t>(cols)), norm(static_cast<std::size_t>(cols));
    for (int r = r0; r < r1; ++r) {
      const float* centre = across.data() + static_cast<std::size_t>(r) * cols;
      std::fill(acc.begin(), acc.end(), 0.0f);
      std::fill(norm.begin(), norm.end(), 0.0f);
      for (int k = -radius; k <= radius; ++k)
        accumulate_tap(
            centre, across.data() + static_cast<std::size_t>(reflect101(r + k, rows)) * cols, cols,
            spatial[static_cast<std::size_t>(k + radius)], range_scale, acc.data(), norm.data());
      float* dst = out + static_cast<std::size_t>(r) * cols;
      for (int c = 0; c < cols; ++c) dst[c] = acc[c] / norm[c];
    }
  });
}

void bilateral_filter(const float* values, int rows, int cols, double sigma_space_px,
                      double sigma_gray, int workers, float* out) {
  const int radius = std::max(1, static_cast<int>(std::lround(1.5 * sigma_space_px)));
  const float range_scale =
      static_cast<float>(-1.0 / (2.0 * sigma_gray * sigma_gray) / std::log(2.0));
  struct Tap {
    int dy, dx;
    float spatial;
  };
  std::vector<Tap> taps;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      if (dx * dx + dy * dy <= radius * radius)
        taps.push_back({dy, dx,
                        static_cast<float>(std::exp(-(dx * dx + dy * dy) /
                                                    (2.0 * sigma_space_px * sigma_space_px)))});
  const int padded_cols = cols + 2 * radius;
  parallel_rows(rows, workers, [&](int r0, int r1, int) {
    // Padded copies of rows r−radius … r+radius, rebuilt per output row (cheap next to the taps).
    std::vector<float> padded(static_cast<std::size_t>(2 * radius + 1) * padded_cols);
    std::vector<float> acc(static_cast<std::size_t>(cols)), norm(static_cast<std::size_t>(cols));
    for (int r = r0; r < r1; ++r) {
      for (int k = -radius; k <= radius; ++k) {
        const float* src = values + static_cast<std::size_t>(reflect101(r + k, rows)) * cols;
        float* dst = padded.data() + static_cast<std::size_t>(k + radius) * padded_cols;
        for (int p = 0; p < padded_cols; ++p) dst[p] = src[reflect101(p - radius, cols)];
      }
      const float* centre = values + static_cast<std::size_t>(r) * cols;
      std::fill(acc.begin(), acc.end(), 0.0f);
      std::fill(norm.begin(), norm.end(), 0.0f);
      for (const Tap& t : taps)
        accumulate_tap(
            centre,
            padded.data() + static_cast<std::size_t>(t.dy + radius) * padded_cols + radius + t.dx,
            cols, t.spatial, range_scale, acc.data(), norm.data());
      float* dst = out + static_cast<std::size_t>(r) * cols;
      for (int c = 0; c < cols; ++c) dst[c] = acc[c] / norm[c];  // the centre tap keeps norm ≥ 1
    }
  });
}

void gaussian_blur(const float* values, int rows, int cols, double sigma_px, int workers,
                   float* out) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_px)));
  std::vector<float> w(static_cast<std::size_t>(2 * radius + 1));
  double total = 0.0;
  for (int k = -radius; k <= radius; ++k) total += std::exp(-0.5 * k * k / (sigma_px * sigma_px));
  for (int k = -radius; k <= radius; ++k)
    w[static_cast<std::size_t>(k + radius)] =
        static_cast<float>(std::exp(-0.5 * k * k / (sigma_px * sigma_px)) / total);
  parallel_rows(rows, workers, [&](int r0, int r1, int) {
    std::vector<float> vertical(static_cast<std::size_t>(cols)),
        padded(static_cast<std::size_t>(cols + 2 * radius));
    for (int r = r0; r < r1; ++r) {
      std::fill(vertical.begin(), vertical.end(), 0.0f);
      for (int k = -radius; k <= radius; ++k) {
        const float* src = values + static_cast<std::size_t>(reflect101(r + k, rows)) * cols;
        const float wk = w[static_cast<std::size_t>(k + radius)];
        for (int c = 0; c < cols; ++c) vertical[c] += wk * src[c];
      }
      for (int p = 0; p < cols + 2 * radius; ++p)
        padded[p] = vertical[reflect101(p - radius, cols)];
      float* dst = out + static_cast<std::size_t>(r) * cols;
      for (int c = 0; c < cols; ++c) dst[c] = 0.0f;
      for (int k = 0; k <= 2 * radius; ++k)
        for (int c = 0; c < cols; ++c) dst[c] += w[k] * padded[c + k];
    }
  });
}

double noise_sigma(const float* v, const std::uint8_t* mask, int rows, int cols) {
  if (rows < 3 || cols < 3) return 0.0;
  double sum = 0.0;
  long long count = 0;
  for (int r = 1; r + 1 < rows; ++r) {
    const float* a = v + static_cast<std::size_t>(r - 1) * cols;
    const float* b = a + cols;
    const float* c = b + cols;
    for (int x = 1; x + 1 < cols; ++x) {
      if (mask != nullptr) {
        const std::uint8_t* m = mask + static_cast<std::size_t>(r - 1) * cols + x - 1;
        if (!(m[0] && m[1] && m[2] && m[cols] && m[cols + 1] && m[cols + 2] && m[2 * cols] &&
              m[2 * cols + 1] && m[2 * cols + 2]))
          continue;
      }
      const float conv = a[x - 1] - 2 * a[x] + a[x + 1] - 2 * (b[x - 1] - 2 * b[x] + b[x + 1]) +
                         c[x - 1] - 2 * c[x] + c[x + 1];
      sum += std::fabs(conv);
      ++count;
    }
  }
  return count > 0 ? std::sqrt(std::acos(-1.0) / 2.0) / 6.0 * sum / static_cast<double>(count)
                   : 0.0;
}

}  // namespace basso::detail
