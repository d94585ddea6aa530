// Pre-smoothing and the noise estimate (see smoothing.h). Bilateral filter: per row, the disc's
// taps are visited one offset at a time over a reflect-101 padded copy of the neighbouring rows, so
// that the inner loop runs along memory and vectorises; the range weight is exp2 of a scaled square
// (fast_exp2).
#include "smoothing.h"

#include <algorithm>
#include <cmath>
#include <numbers>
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

// w[c] = w_s · w_r(shifted[c] − centre[c]): the weight of one tap, the same both ways (the range
// weight depends on d² and (−d)² = d² exactly), so one pass serves the pair.
BASSO_VECTOR_CLONES
void tap_weights(const float* centre, const float* shifted, int cols, float spatial,
                 float range_scale, float* w) {
  for (int c = 0; c < cols; ++c) {
    const float d = shifted[c] - centre[c];
    w[c] = spatial * fast_exp2(range_scale * d * d);
  }
}

// acc += w · v and norm += w (weights already known).
BASSO_VECTOR_CLONES
void accumulate_weighted(const float* w, const float* v, int cols, float* acc, float* norm) {
  for (int c = 0; c < cols; ++c) {
    acc[c] += w[c] * v[c];
    norm[c] += w[c];
  }
}

// The centre tap: its range weight is 2^0 = 1.
void accumulate_centre(const float* v, int cols, float spatial, float* acc, float* norm) {
  for (int c = 0; c < cols; ++c) {
    acc[c] += spatial * v[c];
    norm[c] += spatial;
  }
}

// Each sample's weight to its neighbour k to the right, k = 1..radius, is computed once and used
// by both. Taps are summed in the order −radius … radius for every sample, so the result is the
// same as one exp2 per tap, bit for bit.
struct SymmetricTaps {
  int radius;
  std::vector<float> spatial;  // 2·radius + 1, centre at [radius]
  float range_scale;
};

// One row of the pass along x: `row` (cols) and its reflect-101 padded copy (cols + 2·radius).
void filter_row_x(const float* row, const float* padded, int cols, const SymmetricTaps& t,
                  std::vector<float>& weights, float* acc, float* norm, float* out) {
  const int radius = t.radius;
  const auto at = [&](int k) { return weights.data() + static_cast<std::size_t>(k - 1) * cols; };
  for (int k = 1; k <= radius; ++k)  // weight between c and c + k (reflected past the end)
    tap_weights(row, padded + radius + k, cols, t.spatial[radius + k], t.range_scale, at(k));
  std::fill(acc, acc + cols, 0.0f);
  std::fill(norm, norm + cols, 0.0f);
  for (int k = radius; k >= 1; --k) {  // tap −k: the weight of (c − k, c), reflected before 0
    const int inside = std::min(k, cols);
    for (int c = 0; c < inside; ++c)
      accumulate_tap(row + c, padded + radius + c - k, 1, t.spatial[radius - k], t.range_scale,
                     acc + c, norm + c);
    if (cols > k) accumulate_weighted(at(k), row, cols - k, acc + k, norm + k);
  }
  accumulate_centre(row, cols, t.spatial[radius], acc, norm);
  for (int k = 1; k <= radius; ++k)
    accumulate_weighted(at(k), padded + radius + k, cols, acc, norm);
  for (int c = 0; c < cols; ++c) out[c] = acc[c] / norm[c];
}

// The pass along y over rows [r0, r1) of `in`: the weights between row a and row a + k live in a
// ring of radius + 1 rows (a − radius … a), each row's computed once by this band.
void filter_rows_y(const float* in, int rows, int cols, int r0, int r1, const SymmetricTaps& t,
                   float* out) {
  const int radius = t.radius;
  const auto row_size = static_cast<std::size_t>(cols);
  std::vector<float> ring(static_cast<std::size_t>(radius + 1) * radius * row_size);
  std::vector<float> acc(row_size), norm(row_size);
  const auto row = [&](int r) { return in + static_cast<std::size_t>(reflect101(r, rows)) * cols; };
  const auto weights = [&](int a, int k) {  // between rows a and a + k
    return ring.data() + (static_cast<std::size_t>(a % (radius + 1)) * radius + (k - 1)) * row_size;
  };
  const auto compute = [&](int a) {
    for (int k = 1; k <= radius; ++k)
      tap_weights(row(a), row(a + k), cols, t.spatial[radius + k], t.range_scale, weights(a, k));
  };
  for (int a = std::max(0, r0 - radius); a < r0; ++a) compute(a);
  for (int a = r0; a < r1; ++a) {
    compute(a);
    std::fill(acc.begin(), acc.end(), 0.0f);
    std::fill(norm.begin(), norm.end(), 0.0f);
    const float* centre = row(a);
    for (int k = radius; k >= 1; --k) {
      if (a - k >= 0)
        accumulate_weighted(weights(a - k, k), row(a - k), cols, acc.data(), norm.data());
      else  // reflected above the first row: a tap of its own
        accumulate_tap(centre, row(a - k), cols, t.spatial[radius - k], t.range_scale, acc.data(),
                       norm.data());
    }
    accumulate_centre(centre, cols, t.spatial[radius], acc.data(), norm.data());
    for (int k = 1; k <= radius; ++k)
      accumulate_weighted(weights(a, k), row(a + k), cols, acc.data(), norm.data());
    float* dst = out + static_cast<std::size_t>(a) * cols;
    for (int c = 0; c < cols; ++c) dst[c] = acc[c] / norm[c];
  }
}

// padded[p] = row[reflect101(p − radius)] for p in [0, cols + 2·radius): the row copied whole,
// only the 2·radius border samples reflected.
void pad_reflect101(const float* row, int cols, int radius, float* padded) {
  std::copy(row, row + cols, padded + radius);
  for (int p = 0; p < radius; ++p) {
    padded[p] = row[reflect101(p - radius, cols)];
    padded[radius + cols + p] = row[reflect101(cols + p, cols)];
  }
}

}  // namespace

void separable_bilateral_filter(const float* values, int rows, int cols, double sigma_space_px,
                                double sigma_gray, int workers, float* out) {
  SymmetricTaps t;
  t.radius = std::max(1, static_cast<int>(std::lround(1.5 * sigma_space_px)));
  t.range_scale = static_cast<float>(-1.0 / (2.0 * sigma_gray * sigma_gray) / std::numbers::ln2);
  for (int k = -t.radius; k <= t.radius; ++k)
    t.spatial.push_back(
        static_cast<float>(std::exp(-k * k / (2.0 * sigma_space_px * sigma_space_px))));
  const int radius = t.radius;
  Scratch across(static_cast<std::size_t>(rows) * cols);  // after the pass along x
  parallel_rows(rows, workers, [&](int r0, int r1, int) {
    std::vector<float> padded(static_cast<std::size_t>(cols + 2 * radius));
    std::vector<float> acc(static_cast<std::size_t>(cols)), norm(static_cast<std::size_t>(cols));
    std::vector<float> weights(static_cast<std::size_t>(radius) * cols);
    for (int r = r0; r < r1; ++r) {
      const float* row = values + static_cast<std::size_t>(r) * cols;
      pad_reflect101(row, cols, radius, padded.data());
      filter_row_x(row, padded.data(), cols, t, weights, acc.data(), norm.data(),
                   across.data() + static_cast<std::size_t>(r) * cols);
    }
  });
  parallel_rows(rows, workers, [&](int r0, int r1, int) {
    filter_rows_y(across.data(), rows, cols, r0, r1, t, out);
  });
}

void bilateral_filter(const float* values, int rows, int cols, double sigma_space_px,
                      double sigma_gray, int workers, float* out) {
  const int radius = std::max(1, static_cast<int>(std::lround(1.5 * sigma_space_px)));
  const auto range_scale =
      static_cast<float>(-1.0 / (2.0 * sigma_gray * sigma_gray) / std::numbers::ln2);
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
        pad_reflect101(src, cols, radius, dst);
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
      pad_reflect101(vertical.data(), cols, radius, padded.data());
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
