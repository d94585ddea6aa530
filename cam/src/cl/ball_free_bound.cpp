#include "cl/ball_free_bound.h"

#include <immintrin.h>

namespace basso::cam::detail {

namespace {
// The index of the first row of column c whose tested sample fails, -1 when none.
inline int column_miss(const FreeBoundColumns& b, int c) {
  const double t = (b.origin_x + c * b.pitch - b.x0) * b.ux;
  const double rhs = b.z0 + b.slope * t + b.lift;
  for (int j = 0; j < b.n_rows; ++j) {
    if (b.t_lo && !(t >= b.t_lo[j] && t <= b.t_hi[j])) continue;
    if (!(b.rows[j][c] + b.k_rho[j] <= rhs)) return j;
  }
  return -1;
}

FreeBoundMiss scalar_from(const FreeBoundColumns& b, int c0, int c1) {
  for (int c = c0; c <= c1; ++c)
    if (const int j = column_miss(b, c); j >= 0) return {c, j};
  return {};
}

__attribute__((target("avx2"))) FreeBoundMiss miss_avx2(const FreeBoundColumns& b, int c0, int c1) {
  const __m256d origin = _mm256_set1_pd(b.origin_x), pitch = _mm256_set1_pd(b.pitch);
  const __m256d x0 = _mm256_set1_pd(b.x0), ux = _mm256_set1_pd(b.ux);
  const __m256d z0 = _mm256_set1_pd(b.z0), slope = _mm256_set1_pd(b.slope);
  const __m256d lift = _mm256_set1_pd(b.lift);
  if (c1 - c0 < 3) return scalar_from(b, c0, c1);
  // Four columns a step; the last step is moved back to end at c1 (columns tested twice are
  // harmless: every tested sample must hold, and the first miss is in the columns not yet seen).
  int c = c0;
  for (bool last = false; !last; c += 4) {
    if (c + 3 >= c1) c = c1 - 3, last = true;
    const __m256d cd = _mm256_cvtepi32_pd(_mm_setr_epi32(c, c + 1, c + 2, c + 3));
    const __m256d x = _mm256_add_pd(origin, _mm256_mul_pd(cd, pitch));
    const __m256d t = _mm256_mul_pd(_mm256_sub_pd(x, x0), ux);
    const __m256d rhs = _mm256_add_pd(_mm256_add_pd(z0, _mm256_mul_pd(slope, t)), lift);
    __m256d bad = _mm256_setzero_pd();
    for (int j = 0; j < b.n_rows; ++j) {
      const __m256d v =
          _mm256_add_pd(_mm256_cvtps_pd(_mm_loadu_ps(b.rows[j] + c)), _mm256_set1_pd(b.k_rho[j]));
      __m256d fails = _mm256_cmp_pd(v, rhs, _CMP_NLE_UQ);  // not v <= rhs (NaN fails)
      if (b.t_lo) {
        const __m256d in = _mm256_and_pd(_mm256_cmp_pd(t, _mm256_set1_pd(b.t_lo[j]), _CMP_GE_OQ),
                                         _mm256_cmp_pd(t, _mm256_set1_pd(b.t_hi[j]), _CMP_LE_OQ));
        fails = _mm256_and_pd(fails, in);
      }
      bad = _mm256_or_pd(bad, fails);
    }
    if (_mm256_movemask_pd(bad) != 0) return scalar_from(b, c, c1);  // the sample
  }
  return {};
}
}  // namespace

FreeBoundMiss free_bound_miss_scalar(const FreeBoundColumns& b, int c0, int c1) {
  return scalar_from(b, c0, c1);
}

FreeBoundMiss free_bound_miss(const FreeBoundColumns& b, int c0, int c1) {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2 ? miss_avx2(b, c0, c1) : scalar_from(b, c0, c1);
}

}  // namespace basso::cam::detail
