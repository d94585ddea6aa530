#include <algorithm>

#include "cl/cl_eval.h"
#include "cl/cl_parallel.h"

namespace basso::cam::detail {
namespace {

// to[i] = max(from[i], from[i + width]) within one padded row: doubles a sliding-window width.
// The last `width` entries keep the shorter window; they cover only border samples beyond every
// read (see the stride in pad_field).
void double_window(const float* from, float* to, int stride, int width) {
  for (int i = 0; i + width < stride; ++i) to[i] = std::max(from[i], from[i + width]);
  for (int i = std::max(0, stride - width); i < stride; ++i) to[i] = from[i];
}

}  // namespace

PaddedField pad_field(const float* heights, int rows, int cols, int reach, int row_begin,
                      int row_end, float border, int threads) {
  PaddedField p;
  p.row_begin = row_begin;
  p.row_end = row_end;
  p.cols = cols;
  p.reach = reach;
  // Right slack: output vectors round cols up to kClBlock, a group bound reads kClGroup further.
  p.stride = cols + 2 * reach + kClGroup + 2 * kClBlock;
  const int padded_rows = row_end - row_begin + 2 * reach;
  const std::size_t n = static_cast<std::size_t>(padded_rows) * static_cast<std::size_t>(p.stride);
  p.f.reset(new float[n]);
  p.block_max.reset(new float[n]);
  p.group_max.reset(new float[n]);
  parallel_chunks(padded_rows, 16, threads, [&](int i0, int i1) {
    std::vector<float> tmp(static_cast<std::size_t>(p.stride));
    for (int i = i0; i < i1; ++i) {
      const std::size_t at = static_cast<std::size_t>(i) * static_cast<std::size_t>(p.stride);
      float* f = p.f.get() + at;
      std::fill_n(f, p.stride, border);
      const int r = row_begin - reach + i;
      if (r >= 0 && r < rows)
        std::copy_n(heights + static_cast<std::size_t>(r) * cols, cols, f + reach);
      // Windows 1 -> 2 -> 4 -> 8 -> 16 (block_max) -> 32 -> 64 (group_max).
      float* m = p.block_max.get() + at;
      float* mg = p.group_max.get() + at;
      double_window(f, m, p.stride, 1);
      double_window(m, tmp.data(), p.stride, 2);
      double_window(tmp.data(), m, p.stride, 4);
      double_window(m, tmp.data(), p.stride, 8);
      std::copy_n(tmp.data(), p.stride, m);
      double_window(m, tmp.data(), p.stride, 16);
      double_window(tmp.data(), mg, p.stride, 32);
    }
  });
  static_assert(kClBlock == 16 && kClGroup == 64, "the doubling chain above");
  return p;
}

}  // namespace basso::cam::detail
