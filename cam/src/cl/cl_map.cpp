#include "basso/cam/cl/cl_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

#include "cl/cl_eval.h"
#include "cl/cl_parallel.h"

namespace basso::cam {
namespace {

constexpr int kMaxReachSamples = 1024;  // the padded field grows with (n + 2 R)^2

Result<std::shared_ptr<const detail::ClKernel>> checked_kernel(const Heightfield& field,
                                                               const Tool& tool,
                                                               const ClMapOptions& options) {
  if (auto valid = validate(tool); !valid) return std::unexpected(valid.error());
  if (field.rows <= 0 || field.cols <= 0 || field.heights.empty())
    return fail(ErrorCode::invalid_argument, "CL map of an empty heightfield");
  if (field.heights.size() != static_cast<std::size_t>(field.rows) * field.cols)
    return fail(ErrorCode::invalid_argument,
                "heightfield has " + std::to_string(field.heights.size()) + " heights for " +
                    std::to_string(field.rows) + " x " + std::to_string(field.cols) + " samples");
  if (!std::isfinite(field.pitch_mm) || field.pitch_mm <= 0)
    return fail(ErrorCode::invalid_argument, "heightfield pitch_mm must be a number > 0");
  const double s = options.stock_to_leave_mm;
  if (!std::isfinite(s) || s < 0)
    return fail(ErrorCode::invalid_argument, "stock_to_leave_mm must be a number >= 0");
  if (options.threads < 0) return fail(ErrorCode::invalid_argument, "threads must be >= 0");
  const double reach = (tool.radius_mm() + s) / field.pitch_mm;
  if (reach > kMaxReachSamples)
    return fail(ErrorCode::too_large, "the tool spans " + std::to_string(std::lround(reach)) +
                                          " samples of radius (at most " +
                                          std::to_string(kMaxReachSamples) +
                                          "): coarsen the pitch");
  return detail::cl_kernel(tool, field.pitch_mm, s);
}

// Rows [r0, r1) (clamped to the field) must hold finite heights.
Result<void> check_finite(const Heightfield& field, int r0, int r1) {
  r0 = std::max(r0, 0);
  r1 = std::min(r1, field.rows);
  if (r0 >= r1) return {};
  const std::size_t begin = static_cast<std::size_t>(r0) * field.cols;
  const std::size_t end = static_cast<std::size_t>(r1) * field.cols;
  const float* z = field.heights.data();
  // Branch-free (vectorisable) test first; only a failure looks for the offending sample.
  bool finite = true;
  for (std::size_t i = begin; i < end; ++i)
    finite &= std::fabs(z[i]) <= std::numeric_limits<float>::max();
  if (finite) return {};
  std::size_t i = begin;
  while (std::isfinite(z[i])) ++i;
  return fail(ErrorCode::invalid_argument,
              "heightfield sample (row " + std::to_string(i / field.cols) + ", col " +
                  std::to_string(i % field.cols) + ") is not a finite height");
}

float border_value(const ClMapOptions& options) {
  return options.border == BorderMode::stock_top ? 0.0f : -std::numeric_limits<float>::infinity();
}

}  // namespace

Result<Heightfield> cutter_location_map(const Heightfield& field, const Tool& tool,
                                        const ClMapOptions& options) {
  if (options.cancel.cancelled()) return fail(ErrorCode::cancelled, "CL map cancelled");
  auto kernel = checked_kernel(field, tool, options);
  if (!kernel) return std::unexpected(kernel.error());
  const detail::ClKernel& k = **kernel;
  if (auto finite = check_finite(field, 0, field.rows); !finite)
    return std::unexpected(finite.error());
  const int threads = options.threads > 0 ? options.threads : current_executor().concurrency();
  const detail::PaddedField padded =
      detail::pad_field(field.heights.data(), field.rows, field.cols, k.reach, 0, field.rows,
                        border_value(options), threads);
  Heightfield out = field;
  // The kernel is h_s - s, so the evaluator's maximum already is CL_s (cl_map.h).
  detail::parallel_chunks(field.rows, 8, threads, [&](int r0, int r1) {
    if (options.cancel.cancelled()) return;  // the map is thrown away below
    detail::cl_eval_rows(padded, k, r0, r1, out.heights.data() + out.index(r0, 0), options.simd);
  });
  if (options.cancel.cancelled()) return fail(ErrorCode::cancelled, "CL map cancelled");
  return out;
}

Result<std::vector<float>> cutter_location_row(const Heightfield& field, const Tool& tool, int row,
                                               const ClMapOptions& options) {
  if (options.cancel.cancelled()) return fail(ErrorCode::cancelled, "CL row cancelled");
  auto kernel = checked_kernel(field, tool, options);
  if (!kernel) return std::unexpected(kernel.error());
  if (row < 0 || row >= field.rows)
    return fail(ErrorCode::invalid_argument, "row " + std::to_string(row) + " is outside [0, " +
                                                 std::to_string(field.rows) + ")");
  const detail::ClKernel& k = **kernel;
  if (auto finite = check_finite(field, row - k.reach, row + k.reach + 1); !finite)
    return std::unexpected(finite.error());
  const detail::PaddedField padded =
      detail::pad_field(field.heights.data(), field.rows, field.cols, k.reach, row, row + 1,
                        border_value(options), 1);
  std::vector<float> out(static_cast<std::size_t>(field.cols));
  detail::cl_eval_rows(padded, k, row, row + 1, out.data(), options.simd);
  return out;
}

Result<std::vector<std::vector<float>>> cutter_location_rows(const Heightfield& field,
                                                             const Tool& tool,
                                                             std::span<const int> rows,
                                                             const ClMapOptions& options) {
  if (options.cancel.cancelled()) return fail(ErrorCode::cancelled, "CL rows cancelled");
  auto kernel = checked_kernel(field, tool, options);
  if (!kernel) return std::unexpected(kernel.error());
  const detail::ClKernel& k = **kernel;
  for (const int row : rows) {  // in `rows` order, so the first bad row is the one reported
    if (row < 0 || row >= field.rows)
      return fail(ErrorCode::invalid_argument, "row " + std::to_string(row) + " is outside [0, " +
                                                   std::to_string(field.rows) + ")");
  }
  // Finite heights within reach of each row, each field row tested once.
  std::vector<unsigned char> tested(static_cast<std::size_t>(field.rows), 0);
  for (const int row : rows)
    for (int r = std::max(0, row - k.reach); r <= std::min(field.rows - 1, row + k.reach); ++r) {
      if (tested[r]) continue;
      tested[r] = 1;
      if (auto finite = check_finite(field, r, r + 1); !finite)
        return std::unexpected(finite.error());
    }
  // Bands: runs of consecutive entries that ascend and stay within kBandRows of the run's first.
  constexpr int kBandRows = 64;
  std::vector<std::pair<std::size_t, std::size_t>> bands;  // [begin, end) into rows
  for (std::size_t i = 0; i < rows.size();) {
    std::size_t j = i + 1;
    while (j < rows.size() && rows[j] >= rows[j - 1] && rows[j] - rows[i] < kBandRows) ++j;
    bands.emplace_back(i, j);
    i = j;
  }
  std::vector<std::vector<float>> out(rows.size());
  const int threads = options.threads > 0 ? options.threads : current_executor().concurrency();
  detail::parallel_chunks(static_cast<int>(bands.size()), 1, threads, [&](int b0, int b1) {
    for (int b = b0; b < b1; ++b) {
      if (options.cancel.cancelled()) return;
      const auto [i, j] = bands[static_cast<std::size_t>(b)];
      const detail::PaddedField padded =
          detail::pad_field(field.heights.data(), field.rows, field.cols, k.reach, rows[i],
                            rows[j - 1] + 1, border_value(options), 1);
      for (std::size_t e = i; e < j; ++e) {
        out[e].resize(static_cast<std::size_t>(field.cols));
        detail::cl_eval_rows(padded, k, rows[e], rows[e] + 1, out[e].data(), options.simd);
      }
    }
  });
  if (options.cancel.cancelled()) return fail(ErrorCode::cancelled, "CL rows cancelled");
  return out;
}

}  // namespace basso::cam
