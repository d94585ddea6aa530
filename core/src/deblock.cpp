// JPEG deblocking (basso/core/deblock.h): a ramp instead of a step across 8 × 8 block boundaries
// where both blocks are flat and the step small.

#include "basso/core/deblock.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "basso/base/parallel.h"

namespace basso {
namespace {

// The 8 samples p3 p2 p1 p0 q0 q1 q2 q3 across one boundary, `stride` apart, p0 at `at`.
void filter_boundary(float* at, std::ptrdiff_t stride, const DeblockOptions& o) {
  float v[8];
  for (int i = 0; i < 8; ++i) v[i] = at[(i - 3) * stride];
  const float step = v[4] - v[3];
  if (std::fabs(step) > o.step_limit) return;
  float activity = 0.0f;
  for (int i = 0; i < 3; ++i)
    activity = std::max({activity, std::fabs(v[i + 1] - v[i]), std::fabs(v[i + 5] - v[i + 4])});
  if (activity > o.flat_limit) return;
  const float d = step - 0.5f * ((v[3] - v[2]) + (v[5] - v[4]));
  for (int i = 0; i < 4; ++i) {
    const float w = d * static_cast<float>(7 - 2 * i) / 16.0f;
    at[-i * stride] = v[3 - i] + w;
    at[(i + 1) * stride] = v[4 + i] - w;
  }
}

}  // namespace

DeblockOptions jpeg_deblock_limits(int dc_quantiser) {
  const float unit = static_cast<float>(std::clamp(dc_quantiser, 1, 255)) / 8.0f;
  return {3.0f * unit, unit};
}

void deblock_8x8(std::span<float> samples, int width, int height, int channels,
                 const DeblockOptions& o) {
  if (width < 1 || height < 1 || channels < 1 || o.step_limit <= 0.0f) return;
  if (samples.size() < static_cast<std::size_t>(width) * height * channels) return;
  const std::ptrdiff_t pixel = channels, row = static_cast<std::ptrdiff_t>(width) * channels;
  float* data = samples.data();
  // Row bands in parallel: each vertical boundary lies inside one row.
  const ParallelOptions rows_per_worker{.min_items_per_worker = 64};
  // Vertical boundaries: between columns 8k − 1 and 8k, with 4 samples either side.
  parallel_for(
      height,
      [&](int y0, int y1, int) {
        for (int y = y0; y < y1; ++y)
          for (int x = 8; x + 4 <= width; x += 8)
            for (int k = 0; k < channels; ++k)
              filter_boundary(data + y * row + (x - 1) * pixel + k, pixel, o);
      },
      rows_per_worker);
  // Horizontal boundaries: between rows 8k − 1 and 8k. Boundary k changes rows 8k − 4 .. 8k + 3
  // only, so the boundaries are independent and run in parallel too.
  const int boundaries = height >= 12 ? (height - 4) / 8 : 0;  // y = 8k with y + 4 <= height
  parallel_for(boundaries,
               [&](int b0, int b1, int) {
                 for (int b = b0; b < b1; ++b) {
                   const int y = 8 * (b + 1);
                   for (int x = 0; x < width; ++x)
                     for (int k = 0; k < channels; ++k)
                       filter_boundary(data + (y - 1) * row + x * pixel + k, row, o);
                 }
               },
               {.min_items_per_worker = 8});
}

}  // namespace basso
