// compare_to_target: carved stock vs the relief it should become.

#include <algorithm>
#include <cmath>
#include <optional>

#include "basso/cam/simulate/dry_run.h"
#include "simulate/dry_run_sampling.h"

namespace basso::cam {

namespace detail {

std::optional<double> sample_bilinear(const Heightfield& f, double x, double y) {
  const double fc = (x - f.origin_x_mm) / f.pitch_mm, fr = (y - f.origin_y_mm) / f.pitch_mm;
  constexpr double eps = 1e-6;
  if (fc < -eps || fr < -eps || fc > f.cols - 1 + eps || fr > f.rows - 1 + eps) return std::nullopt;
  const int c0 = std::clamp(static_cast<int>(std::floor(fc)), 0, std::max(0, f.cols - 2));
  const int r0 = std::clamp(static_cast<int>(std::floor(fr)), 0, std::max(0, f.rows - 2));
  const int c1 = std::min(c0 + 1, f.cols - 1), r1 = std::min(r0 + 1, f.rows - 1);
  const double tx = std::clamp(fc - c0, 0.0, 1.0), ty = std::clamp(fr - r0, 0.0, 1.0);
  const double top = f.at(r1, c0) * (1 - tx) + f.at(r1, c1) * tx;
  const double bottom = f.at(r0, c0) * (1 - tx) + f.at(r0, c1) * tx;
  return bottom * (1 - ty) + top * ty;
}

}  // namespace detail

Result<TargetComparison> compare_to_target(const Heightfield& carved, const Heightfield& target,
                                           double tolerance_mm) {
  if (carved.empty() || target.empty())
    return fail(ErrorCode::invalid_argument, "carved stock and target must not be empty");
  if (!(target.pitch_mm > 0) || !(tolerance_mm >= 0))
    return fail(ErrorCode::invalid_argument, "target pitch must be > 0 and the tolerance >= 0");
  const bool same_grid = carved.rows == target.rows && carved.cols == target.cols &&
                         carved.pitch_mm == target.pitch_mm &&
                         carved.origin_x_mm == target.origin_x_mm &&
                         carved.origin_y_mm == target.origin_y_mm;
  TargetComparison out;
  out.tolerance_mm = tolerance_mm;
  std::vector<float> residual;  // carved - target where >= 0
  residual.reserve(carved.size());
  double sum = 0.0;
  std::size_t within = 0;
  for (int r = 0; r < carved.rows; ++r)
    for (int c = 0; c < carved.cols; ++c) {
      double t;
      if (same_grid) {
        t = target.at(r, c);
      } else {
        auto v = detail::sample_bilinear(target, carved.x_mm(c), carved.y_mm(r));
        if (!v) continue;
        t = *v;
      }
      const double diff = carved.at(r, c) - t;  // > 0: stock left; < 0: gouge
      ++out.samples;
      if (std::abs(diff) <= tolerance_mm) ++within;
      if (-diff > out.max_gouge_mm) {
        out.max_gouge_mm = -diff;
        out.max_gouge_at = {carved.x_mm(c), carved.y_mm(r), carved.at(r, c)};
      }
      const double left = std::max(0.0, diff);
      residual.push_back(static_cast<float>(left));
      sum += left;
      out.residual_max_mm = std::max(out.residual_max_mm, left);
    }
  if (out.samples == 0)
    return fail(ErrorCode::invalid_argument, "the target does not overlap the stock");
  out.residual_mean_mm = sum / static_cast<double>(out.samples);
  const std::size_t k = std::min(residual.size() - 1,
                                 static_cast<std::size_t>(std::ceil(0.95 * residual.size())) - 1);
  std::nth_element(residual.begin(), residual.begin() + static_cast<std::ptrdiff_t>(k),
                   residual.end());
  out.residual_p95_mm = residual[k];
  out.within_tolerance_share = static_cast<double>(within) / static_cast<double>(out.samples);
  return out;
}

}  // namespace basso::cam
