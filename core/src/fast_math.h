#pragma once
// Private: branch-free float log2 / exp2 / pow that GCC vectorises, for the per-sample powers of
// the relief pipeline (Fattal attenuation, gamma) — std::pow costs ~20 ns a call, a whole 1024²
// relief budget in itself. Accuracy: relative error ≤ 1.5e-6 for x in 2^±60, e in [−0.5, 1]
// (measured against double std::pow), and the whole pipeline is checked against a std::pow
// reference in tests/core/bas_relief_test.cpp.

#include <bit>
#include <cstdint>

// Hot per-row loops are compiled twice, for x86-64-v3 (AVX2 + FMA: twice the vector width) and
// for the baseline, and picked at load time (GCC function multiversioning). Off under the
// sanitizers, whose start-up runs after ifunc resolution.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__)
#define BASSO_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define BASSO_VECTOR_CLONES
#endif

namespace basso::detail {

// Value (not reference) min / max / clamp: std::clamp returns a reference, which keeps GCC from
// if-converting (and so vectorising) the loops that use it.
inline float min_value(float a, float b) { return b < a ? b : a; }
inline float max_value(float a, float b) { return a < b ? b : a; }
inline float clamp_value(float x, float lo, float hi) { return min_value(max_value(x, lo), hi); }

// Reductions in kLanes independent partial results, so GCC vectorises them without
// -ffast-math (which it needs to reorder one running sum / min / max).
constexpr int kLanes = 8;

// Σ f(i) for i in [begin, end).
template <class F>
float lane_sum(int begin, int end, F&& f) {
  float lanes[kLanes] = {};
  int i = begin;
  for (; i + kLanes <= end; i += kLanes)
    for (int k = 0; k < kLanes; ++k) lanes[k] += f(i + k);
  float total = 0.0f;
  for (; i < end; ++i) total += f(i);
  for (int k = 0; k < kLanes; ++k) total += lanes[k];
  return total;
}

// The literals below are the series' own coefficients, written to float precision; some only
// resemble std::numbers constants (0.577078016 is not the Euler–Mascheroni constant).
// NOLINTBEGIN(modernize-use-std-numbers)

// log2(x) for normal, finite x > 0 (no denormals, zero, NaN or infinity).
inline float fast_log2(float x) {
  const auto bits = std::bit_cast<std::uint32_t>(x);
  int exponent = static_cast<int>((bits >> 23) & 0xffu) - 127;
  auto m = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u);  // mantissa in [1, 2)
  const bool high = m > 1.41421356f;  // reduce to [√½, √2): |t| ≤ 0.1716 below
  m = high ? m * 0.5f : m;
  exponent += high ? 1 : 0;
  // log2(m) = (2/ln 2)·atanh(t), t = (m−1)/(m+1): the odd series to t⁹ (error < 1e-9).
  const float t = (m - 1.0f) / (m + 1.0f);
  const float t2 = t * t;
  const float series =
      2.88539008f +
      t2 * (0.961796694f + t2 * (0.577078016f + t2 * (0.412198583f + t2 * 0.320598898f)));
  return static_cast<float>(exponent) + t * series;
}

// 2^y for y in [−126, 126] (clamped there).
inline float fast_exp2(float y) {
  y = y < -126.0f ? -126.0f : (y > 126.0f ? 126.0f : y);
  const int n = static_cast<int>(y + 127.5f) - 127;  // round(y); y + 127.5 > 0 so truncation floors
  const float f = y - static_cast<float>(n);         // in [−0.5, 0.5]
  // 2^f = e^(f ln 2), Taylor to degree 7 (error < 2e-9 on [−0.5, 0.5]).
  const float z = f * 0.693147181f;
  const float p =
      1.0f + z * (1.0f + z * (0.5f + z * (0.166666667f +
                                          z * (0.0416666667f +
                                               z * (0.00833333333f +
                                                    z * (0.00138888889f + z * 0.000198412698f))))));
  return p * std::bit_cast<float>(static_cast<std::uint32_t>(n + 127) << 23);
}
// NOLINTEND(modernize-use-std-numbers)

// x^e for normal x > 0.
inline float fast_pow(float x, float e) { return fast_exp2(e * fast_log2(x)); }

}  // namespace basso::detail
