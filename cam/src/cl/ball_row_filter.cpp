#include "cl/ball_row_filter.h"

#include <immintrin.h>

namespace basso::cam::detail {

namespace {
// One sample: the scan's tests (gouge_scan_ball_x.cpp, visit_row), true when none rejects it.
inline bool candidate(const BallRowFilter& f, float height, int c) {
  const double fq = static_cast<double>(height) + f.stock;
  if (f.floor >= fq) return false;
  const double t = (f.origin_x + c * f.pitch - f.x0) * f.ux;
  if (f.z_line + f.slope * t >= fq) return false;
  return !(t <= f.lo_a || t >= f.hi_a);
}

// Four samples per step with the same operations (no FMA: the target is AVX2 only, so nothing is
// contracted); ordered comparisons are false for NaN, as the scalar ones.
__attribute__((target("avx2"))) std::uint32_t candidates_avx2(const BallRowFilter& f,
                                                              const float* row, int k0, int n) {
  const __m256d stock = _mm256_set1_pd(f.stock), floor = _mm256_set1_pd(f.floor);
  const __m256d origin = _mm256_set1_pd(f.origin_x), pitch = _mm256_set1_pd(f.pitch);
  const __m256d x0 = _mm256_set1_pd(f.x0), ux = _mm256_set1_pd(f.ux);
  const __m256d z_line = _mm256_set1_pd(f.z_line), slope = _mm256_set1_pd(f.slope);
  const __m256d lo = _mm256_set1_pd(f.lo_a), hi = _mm256_set1_pd(f.hi_a);
  std::uint32_t out = 0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const int c = k0 + i;
    const __m256d fq = _mm256_add_pd(_mm256_cvtps_pd(_mm_loadu_ps(row + c)), stock);
    const __m256d cd = _mm256_cvtepi32_pd(_mm_setr_epi32(c, c + 1, c + 2, c + 3));
    const __m256d x = _mm256_add_pd(origin, _mm256_mul_pd(cd, pitch));
    const __m256d t = _mm256_mul_pd(_mm256_sub_pd(x, x0), ux);
    const __m256d zt = _mm256_add_pd(z_line, _mm256_mul_pd(slope, t));
    __m256d reject = _mm256_cmp_pd(floor, fq, _CMP_GE_OQ);
    reject = _mm256_or_pd(reject, _mm256_cmp_pd(zt, fq, _CMP_GE_OQ));
    reject = _mm256_or_pd(reject, _mm256_cmp_pd(t, lo, _CMP_LE_OQ));
    reject = _mm256_or_pd(reject, _mm256_cmp_pd(t, hi, _CMP_GE_OQ));
    out |= static_cast<std::uint32_t>(~_mm256_movemask_pd(reject) & 0xF) << i;
  }
  for (; i < n; ++i)
    if (candidate(f, row[k0 + i], k0 + i)) out |= 1u << i;
  return out;
}
}  // namespace

std::uint32_t ball_row_candidates_scalar(const BallRowFilter& f, const float* row, int k0, int n) {
  std::uint32_t out = 0;
  for (int i = 0; i < n; ++i)
    if (candidate(f, row[k0 + i], k0 + i)) out |= 1u << i;
  return out;
}

std::uint32_t ball_row_candidates(const BallRowFilter& f, const float* row, int k0, int n) {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2 ? candidates_avx2(f, row, k0, n) : ball_row_candidates_scalar(f, row, k0, n);
}

}  // namespace basso::cam::detail
