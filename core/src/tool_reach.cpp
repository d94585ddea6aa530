// Parabolic closing (see tool_reach.h): dilation = −(lower envelope of −z), erosion = lower
// envelope of the dilation, each separable into a pass along rows and one along columns.
#include "tool_reach.h"

#include <cstddef>
#include <limits>
#include <vector>

#include "parallel_rows.h"

namespace basso::detail {
namespace {

// d[q] = min_p (f[p] + a (q − p)²) for q in [0, n) (FH 2012, Algorithm 1); v, z scratch of n, n+1.
void lower_envelope(const float* f, int n, double a, float* d, std::vector<int>& v,
                    std::vector<double>& z) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    double s;
    for (;;) {  // ends at k = 0 at the latest: z[0] = −∞
      const int p = v[k];
      s = ((f[q] + a * q * q) - (f[p] + a * static_cast<double>(p) * p)) / (2.0 * a * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = static_cast<float>(a * dq * dq + f[v[k]]);
  }
}

// One separable pass of the lower envelope over rows (along = true) or columns; `negate` works on
// −z and gives back −result (for the dilation).
void pass(float* z, int rows, int cols, double a, bool along_rows, bool negate, int workers) {
  const int lines = along_rows ? rows : cols, length = along_rows ? cols : rows;
  parallel_rows(lines, workers, [&](int l0, int l1, int) {
    std::vector<float> in(static_cast<std::size_t>(length)), out(static_cast<std::size_t>(length));
    std::vector<int> v(static_cast<std::size_t>(length));
    std::vector<double> breaks(static_cast<std::size_t>(length) + 1);
    const float sign = negate ? -1.0f : 1.0f;
    for (int l = l0; l < l1; ++l) {
      const std::size_t step = along_rows ? 1 : static_cast<std::size_t>(cols);
      float* base = along_rows ? z + static_cast<std::size_t>(l) * cols : z + l;
      for (int i = 0; i < length; ++i) in[i] = sign * base[i * step];
      lower_envelope(in.data(), length, a, out.data(), v, breaks);
      for (int i = 0; i < length; ++i) base[i * step] = sign * out[i];
    }
  });
}

}  // namespace

void close_by_ball(float* z, int rows, int cols, double pitch_mm, double radius_mm, int workers) {
  const double a = pitch_mm * pitch_mm / (2.0 * radius_mm);  // q(u) per squared sample step, mm
  pass(z, rows, cols, a, true, true, workers);               // dilation
  pass(z, rows, cols, a, false, true, workers);
  pass(z, rows, cols, a, true, false, workers);  // erosion
  pass(z, rows, cols, a, false, false, workers);
}

}  // namespace basso::detail
