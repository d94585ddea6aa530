#pragma once
// The CL evaluator: the field padded by the kernel reach (border samples per BorderMode) and the
// chord sweep over it. Private to basso_cam.

#include <memory>
#include <vector>

#include "cl/cl_kernel.h"

namespace basso::cam::detail {

// Rows [row_begin - reach, row_end + reach) of the field, each padded left by `reach` and right by
// reach + slack samples of the border value, so the evaluator reads without bounds checks.
struct PaddedField {
  int row_begin = 0;           // first output row covered
  int row_end = 0;             // one past the last output row covered
  int cols = 0;                // output columns
  int reach = 0;               // padding, samples
  int stride = 0;              // floats per padded row
  std::unique_ptr<float[]> f;  // (row_end - row_begin + 2 reach) * stride heights
  // block_max[i] = max of f[i .. i + kClBlock): upper bound of a pruning block for 16 outputs;
  // group_max[i] = max of f[i .. i + kClGroup), the same for a group of blocks.
  std::unique_ptr<float[]> block_max;
  std::unique_ptr<float[]> group_max;

  // Height row of output-row offset dy from output row r, pointing at column 0.
  const float* row(int r, int dy) const {
    return f.get() + static_cast<std::size_t>(r - row_begin + reach + dy) * stride + reach;
  }
  const float* max_row(int r, int dy) const {
    return block_max.get() + static_cast<std::size_t>(r - row_begin + reach + dy) * stride + reach;
  }
  const float* group_max_row(int r, int dy) const {
    return group_max.get() + static_cast<std::size_t>(r - row_begin + reach + dy) * stride + reach;
  }
};

// heights: rows * cols row-major; outside samples get `border` (0 or -infinity). Uses up to
// `threads` threads.
PaddedField pad_field(const float* heights, int rows, int cols, int reach, int row_begin,
                      int row_end, float border, int threads);

// CL of output rows [r0, r1) (within the padded range) into out[(r - r0) * cols + c]. simd: use
// AVX-512 when the CPU has it (otherwise the portable code).
void cl_eval_rows(const PaddedField& field, const ClKernel& kernel, int r0, int r1, float* out,
                  bool simd);

}  // namespace basso::cam::detail
