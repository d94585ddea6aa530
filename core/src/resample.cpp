// Picture → sample grid (see resample.h): separable resampling, each axis on its own — area
// weights where the axis shrinks (every source pixel counts by the part of it an output sample
// covers, like OpenCV's INTER_AREA), Keys cubic convolution (a = −1/2, Keys 1981, eq. 15) where it
// grows, so that enlarged pictures have no unevenly spaced samples (issue 12, item 3).
#include "basso/core/resample.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "basso/base/parallel.h"
#include "dct_poisson.h"

namespace basso {
namespace {

std::unexpected<Error> bad_field(const char* field, const std::string& message) {
  Error e{ErrorCode::invalid_argument, message};
  e.field = field;
  return std::unexpected(e);
}

// Output sample j = Σ_k weight[j·width + k] · source[first[j] + k] along one axis.
struct Taps {
  int width = 0;
  std::vector<int> first;
  std::vector<float> weight;
};

// Keys' cubic convolution kernel with a = −1/2 (Catmull-Rom): reproduces quadratics exactly.
double keys(double x) {
  x = std::fabs(x);
  if (x < 1) return (1.5 * x - 2.5) * x * x + 1;
  if (x < 2) return ((-0.5 * x + 2.5) * x - 4) * x + 2;
  return 0;
}

// Taps mapping `from` source samples onto `to` output samples (pixel centres aligned, borders
// replicated); weights sum to 1.
Taps axis_taps(int from, int to) {
  Taps t;
  const double scale = static_cast<double>(from) / to;  // source pixels per output sample
  if (to > from) {                                      // enlarge: cubic
    t.width = 4;
    t.first.resize(static_cast<std::size_t>(to));
    t.weight.assign(static_cast<std::size_t>(to) * 4, 0.0f);
    for (int j = 0; j < to; ++j) {
      const double x = (j + 0.5) * scale - 0.5;
      const int base = static_cast<int>(std::floor(x)) - 1;
      t.first[j] = std::clamp(base, 0, std::max(0, from - 4));
      for (int k = 0; k < 4; ++k) {
        const int src = std::clamp(base + k, 0, from - 1);  // replicate the border
        t.weight[static_cast<std::size_t>(j) * 4 + (src - t.first[j])] +=
            static_cast<float>(keys(x - (base + k)));
      }
    }
    if (from < 4) {  // fewer than 4 source samples: taps past the end are never used
      t.width = from;
      std::vector<float> w(static_cast<std::size_t>(to) * from);
      for (int j = 0; j < to; ++j)
        for (int k = 0; k < from; ++k)
          w[static_cast<std::size_t>(j) * from + k] = t.weight[static_cast<std::size_t>(j) * 4 + k];
      t.weight = std::move(w);
    }
    return t;
  }
  // shrink (or keep): area
  t.width = std::min(from, static_cast<int>(std::ceil(scale)) + 1);
  t.first.resize(static_cast<std::size_t>(to));
  t.weight.assign(static_cast<std::size_t>(to) * t.width, 0.0f);
  for (int j = 0; j < to; ++j) {
    const double lo = j * scale, hi = (j + 1) * scale;
    const int first = static_cast<int>(std::floor(lo));
    t.first[j] = std::min(first, std::max(0, from - t.width));
    for (int src = first; src < from && src < hi; ++src) {
      const double overlap = std::min(hi, src + 1.0) - std::max(lo, static_cast<double>(src));
      if (overlap > 0)
        t.weight[static_cast<std::size_t>(j) * t.width + (src - t.first[j])] +=
            static_cast<float>(overlap / scale);
    }
  }
  return t;
}

}  // namespace

Result<SampleGrid> grid_for_picture(int image_rows, int image_cols, const GridRequest& q) {
  if (image_rows < 1 || image_cols < 1)
    return fail(ErrorCode::invalid_argument, "the picture is empty (" + std::to_string(image_cols) +
                                                 " x " + std::to_string(image_rows) + " pixels)");
  if (!std::isfinite(q.pitch_mm) || q.pitch_mm <= 0)
    return bad_field("pitch_mm",
                     "must be a finite number > 0 mm (got " + std::to_string(q.pitch_mm) + ")");
  if (!std::isfinite(q.width_mm) || q.width_mm < 0)
    return bad_field("width_mm",
                     "must be a finite number > 0 mm (got " + std::to_string(q.width_mm) + ")");
  if (!std::isfinite(q.height_mm) || q.height_mm < 0)
    return bad_field("height_mm",
                     "must be a finite number > 0 mm (got " + std::to_string(q.height_mm) + ")");
  if (!std::isfinite(q.max_megasamples) || q.max_megasamples <= 0)
    return bad_field("max_megasamples", "must be a finite number > 0");
  if (q.width_mm == 0 && q.height_mm == 0)
    return bad_field("width_mm", "give a width or a height > 0 mm");

  const double aspect = static_cast<double>(image_rows) / image_cols;  // height / width
  const bool by_width = q.width_mm > 0;
  const double side_mm = by_width ? q.width_mm : q.height_mm;
  const double other_mm = by_width ? side_mm * aspect : side_mm / aspect;
  const double side_samples = std::round(side_mm / q.pitch_mm) + 1;
  const double other_estimate = std::round(other_mm / q.pitch_mm) + 1;
  if (side_samples * other_estimate > q.max_megasamples * 1e6 || side_samples > 1e9)
    return fail(ErrorCode::too_large, "a " + std::to_string(side_mm) + " mm relief at " +
                                          std::to_string(q.pitch_mm) + " mm pitch needs about " +
                                          std::to_string((side_samples * other_estimate) / 1e6) +
                                          " million samples, over the limit of " +
                                          std::to_string(q.max_megasamples) +
                                          " (use a larger pitch)");
  const int side = std::max(2, static_cast<int>(side_samples));
  const double pitch = side_mm / (side - 1);
  const int other = std::max(2, static_cast<int>(std::round(other_mm / pitch)) + 1);
  SampleGrid grid;
  grid.pitch_mm = pitch;
  grid.cols = by_width ? side : other;
  grid.rows = by_width ? other : side;
  return grid;
}

Result<GrayImage> resample(const GrayImage& image, int rows, int cols) {
  if (image.rows < 1 || image.cols < 1 ||
      image.size() != static_cast<std::size_t>(image.rows) * image.cols)
    return fail(ErrorCode::invalid_argument, "cannot resample an empty or inconsistent image");
  if (!image.mask.empty() && image.mask.size() != image.size())
    return fail(ErrorCode::invalid_argument, "image mask size does not match its pixels");
  if (rows < 1 || cols < 1)
    return fail(ErrorCode::invalid_argument, "target size " + std::to_string(cols) + " x " +
                                                 std::to_string(rows) + " must be at least 1 x 1");
  if (rows == image.rows && cols == image.cols) return image;

  const Taps across = axis_taps(image.cols, cols), down = axis_taps(image.rows, rows);
  // Pass 1 along rows: image.rows × cols. Both passes split by rows over the executor
  // (basso/base/parallel.h); each output row is a fixed sum, so any split gives the same result.
  // Uninitialised (pass 1 writes every sample) and pooled: no zeroing pass over fresh pages.
  detail::Scratch wide(static_cast<std::size_t>(image.rows) * cols);
  const ParallelOptions bands{.min_items_per_worker = 32};
  parallel_for(
      image.rows,
      [&](int r0, int r1, int) {
        for (int r = r0; r < r1; ++r) {
          const float* src = image.values.data() + image.index(r, 0);
          float* dst = wide.data() + static_cast<std::size_t>(r) * cols;
          for (int j = 0; j < cols; ++j) {
            const float* w = across.weight.data() + static_cast<std::size_t>(j) * across.width;
            const float* s = src + across.first[j];
            float sum = 0.0f;
            for (int k = 0; k < across.width; ++k) sum += w[k] * s[k];
            dst[j] = sum;
          }
        }
      },
      bands);
  // Pass 2 down the columns (whole rows at a time, so the inner loop runs along memory).
  GrayImage out(rows, cols);
  parallel_for(
      rows,
      [&](int i0, int i1, int) {
        for (int i = i0; i < i1; ++i) {
          float* dst = out.values.data() + out.index(i, 0);
          const float* w = down.weight.data() + static_cast<std::size_t>(i) * down.width;
          for (int k = 0; k < down.width; ++k) {
            if (w[k] == 0.0f) continue;
            const float* src = wide.data() + static_cast<std::size_t>(down.first[i] + k) * cols;
            for (int c = 0; c < cols; ++c) dst[c] += w[k] * src[c];
          }
          for (int c = 0; c < cols; ++c) dst[c] = std::clamp(dst[c], 0.0f, 1.0f);  // overshoot
        }
      },
      bands);
  if (!image.mask.empty()) {  // nearest neighbour keeps the mask 0/1
    out.mask.resize(out.size());
    for (int i = 0; i < rows; ++i) {
      const int r = std::min(image.rows - 1, static_cast<int>((i + 0.5) * image.rows / rows));
      for (int j = 0; j < cols; ++j) {
        const int c = std::min(image.cols - 1, static_cast<int>((j + 0.5) * image.cols / cols));
        out.mask[out.index(i, j)] = image.mask[image.index(r, c)];
      }
    }
  }
  return out;
}

}  // namespace basso
