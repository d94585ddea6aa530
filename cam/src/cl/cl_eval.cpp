// The chord sweep. For output row r, chord dy and 16 output columns c0..c0+15 (one vector), each
// block of the chord contributes max over its dx of [f(r + dy, c + dx) - g(dx, dy)]. A block is
// skipped when its exact upper bound — the sliding maximum of f over the block's columns minus the
// block's least g — cannot beat the current value in any lane, and costs one vector max when g is
// constant over it (flat cutters). Every skip is exact: the result is the brute-force maximum.
// Chords are visited from dy = 0 outward so the running value rises early and prunes more.
#include <immintrin.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

#include "cl/cl_eval.h"

namespace basso::cam::detail {
namespace {

static_assert(kClBlock == 16, "the AVX-512 sweep holds one block of outputs in a register");

// One chord of one output row, flattened to raw pointers (kernel arrays offset to the chord).
struct Chord {
  const float* f;                   // heights of the chord's source row at output column 0
  const float* m;                   // their sliding kClBlock maxima
  const float* mg;                  // their sliding kClGroup maxima
  const float* g;                   // g[dx], dx in [-w, w]
  const int* first;                 // per block: first dx
  const int* end;                   // per block: one past the last dx
  const float* g_min;               // per block: least g
  const unsigned char* flat;        // per block: constant g over a full block
  const std::size_t* group_block;   // per group: first block (absolute), one extra at the end
  const int* group_first;           // per group: first dx
  const float* group_min;           // per group: least g
  const unsigned char* group_flat;  // per group: constant g over a full group
  std::size_t groups;
  std::size_t block_base;  // absolute index of the chord's first block
  int vectors;             // output vectors of kClBlock columns
  float* acc;              // running CL of the output row, vectors * kClBlock floats
};

// Portable: 16 lanes as plain loops, which the compiler vectorises for the baseline target.
bool any_greater(const float* m, float gm, const float* a) {
  bool any = false;
  for (int l = 0; l < kClBlock; ++l) any |= m[l] - gm > a[l];
  return any;
}

void sweep_chord_generic(const Chord& ch) {
  for (int v = 0; v < ch.vectors; ++v) {
    const int c0 = v * kClBlock;
    float a[kClBlock];
    std::copy_n(ch.acc + c0, kClBlock, a);
    for (std::size_t j = 0; j < ch.groups; ++j) {
      const float* mg = ch.mg + c0 + ch.group_first[j];
      if (ch.group_flat[j]) {
        for (int l = 0; l < kClBlock; ++l) a[l] = std::max(a[l], mg[l] - ch.group_min[j]);
        continue;
      }
      if (!any_greater(mg, ch.group_min[j], a)) continue;
      for (std::size_t b = ch.group_block[j] - ch.block_base;
           b < ch.group_block[j + 1] - ch.block_base; ++b) {
        const float* m = ch.m + c0 + ch.first[b];
        if (ch.flat[b]) {
          for (int l = 0; l < kClBlock; ++l) a[l] = std::max(a[l], m[l] - ch.g_min[b]);
          continue;
        }
        if (!any_greater(m, ch.g_min[b], a)) continue;
        for (int dx = ch.first[b]; dx < ch.end[b]; ++dx) {
          const float* f = ch.f + c0 + dx;
          const float gd = ch.g[dx];
          for (int l = 0; l < kClBlock; ++l) a[l] = std::max(a[l], f[l] - gd);
        }
      }
    }
    std::copy_n(a, kClBlock, ch.acc + c0);
  }
}

// GCC 12 false positive inside avx512fintrin.h (_mm512_max_ps's undefined pass-through operand).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// The same with one AVX-512 register per output vector (no library calls inside: target-specific
// code must not leak into inline functions shared with the generic path).
__attribute__((target("avx512f"))) inline __m512 sweep_block_avx512(const Chord& ch, std::size_t b,
                                                                    int c0, __m512 a) {
  const int first = ch.first[b];
  const __m512 bound =
      _mm512_sub_ps(_mm512_loadu_ps(ch.m + c0 + first), _mm512_set1_ps(ch.g_min[b]));
  if (ch.flat[b]) return _mm512_max_ps(a, bound);
  if (_mm512_cmp_ps_mask(bound, a, _CMP_GT_OQ) == 0) return a;
  // Four independent max chains: vmaxps latency, not throughput, bounds a single chain.
  const int end = ch.end[b];
  const float* f = ch.f + c0;
  const float* g = ch.g;
  __m512 a1 = a, a2 = a, a3 = a;
  int dx = first;
  for (; dx + 4 <= end; dx += 4) {
    a = _mm512_max_ps(a, _mm512_sub_ps(_mm512_loadu_ps(f + dx), _mm512_set1_ps(g[dx])));
    a1 = _mm512_max_ps(a1, _mm512_sub_ps(_mm512_loadu_ps(f + dx + 1), _mm512_set1_ps(g[dx + 1])));
    a2 = _mm512_max_ps(a2, _mm512_sub_ps(_mm512_loadu_ps(f + dx + 2), _mm512_set1_ps(g[dx + 2])));
    a3 = _mm512_max_ps(a3, _mm512_sub_ps(_mm512_loadu_ps(f + dx + 3), _mm512_set1_ps(g[dx + 3])));
  }
  for (; dx < end; ++dx)
    a = _mm512_max_ps(a, _mm512_sub_ps(_mm512_loadu_ps(f + dx), _mm512_set1_ps(g[dx])));
  return _mm512_max_ps(_mm512_max_ps(a, a1), _mm512_max_ps(a2, a3));
}

__attribute__((target("avx512f"))) void sweep_chord_avx512(const Chord& ch) {
  for (int v = 0; v < ch.vectors; ++v) {
    const int c0 = v * kClBlock;
    __m512 a = _mm512_loadu_ps(ch.acc + c0);
    for (std::size_t j = 0; j < ch.groups; ++j) {
      const __m512 bound = _mm512_sub_ps(_mm512_loadu_ps(ch.mg + c0 + ch.group_first[j]),
                                         _mm512_set1_ps(ch.group_min[j]));
      if (ch.group_flat[j]) {
        a = _mm512_max_ps(a, bound);
        continue;
      }
      if (_mm512_cmp_ps_mask(bound, a, _CMP_GT_OQ) == 0) continue;
      const std::size_t b1 = ch.group_block[j + 1] - ch.block_base;
      for (std::size_t b = ch.group_block[j] - ch.block_base; b < b1; ++b)
        a = sweep_block_avx512(ch, b, c0, a);
    }
    _mm512_storeu_ps(ch.acc + c0, a);
  }
}
#pragma GCC diagnostic pop

// The same with AVX2: two 8-lane registers per output vector. max(v, a) keeps a when they are
// equal, as std::max(a, v) does, so the results are the portable path's bit for bit (+0 / -0 too).
struct Lanes16 {
  __m256 lo, hi;
};

__attribute__((target("avx2"))) inline Lanes16 max_bound_avx2(const float* m, float g_min,
                                                              Lanes16 a, bool* any_greater) {
  const __m256 gm = _mm256_set1_ps(g_min);
  const __m256 lo = _mm256_sub_ps(_mm256_loadu_ps(m), gm);
  const __m256 hi = _mm256_sub_ps(_mm256_loadu_ps(m + 8), gm);
  *any_greater = _mm256_movemask_ps(_mm256_or_ps(_mm256_cmp_ps(lo, a.lo, _CMP_GT_OQ),
                                                 _mm256_cmp_ps(hi, a.hi, _CMP_GT_OQ))) != 0;
  return {_mm256_max_ps(lo, a.lo), _mm256_max_ps(hi, a.hi)};
}

__attribute__((target("avx2"))) inline Lanes16 sweep_block_avx2(const Chord& ch, std::size_t b,
                                                                int c0, Lanes16 a) {
  bool any = false;
  const Lanes16 flat = max_bound_avx2(ch.m + c0 + ch.first[b], ch.g_min[b], a, &any);
  if (ch.flat[b]) return flat;
  if (!any) return a;
  const float* f = ch.f + c0;
  for (int dx = ch.first[b]; dx < ch.end[b]; ++dx) {
    const __m256 g = _mm256_set1_ps(ch.g[dx]);
    a.lo = _mm256_max_ps(_mm256_sub_ps(_mm256_loadu_ps(f + dx), g), a.lo);
    a.hi = _mm256_max_ps(_mm256_sub_ps(_mm256_loadu_ps(f + dx + 8), g), a.hi);
  }
  return a;
}

__attribute__((target("avx2"))) void sweep_chord_avx2(const Chord& ch) {
  for (int v = 0; v < ch.vectors; ++v) {
    const int c0 = v * kClBlock;
    Lanes16 a{_mm256_loadu_ps(ch.acc + c0), _mm256_loadu_ps(ch.acc + c0 + 8)};
    for (std::size_t j = 0; j < ch.groups; ++j) {
      bool any = false;
      const Lanes16 flat = max_bound_avx2(ch.mg + c0 + ch.group_first[j], ch.group_min[j], a, &any);
      if (ch.group_flat[j]) {
        a = flat;
        continue;
      }
      if (!any) continue;
      const std::size_t b1 = ch.group_block[j + 1] - ch.block_base;
      for (std::size_t b = ch.group_block[j] - ch.block_base; b < b1; ++b)
        a = sweep_block_avx2(ch, b, c0, a);
    }
    _mm256_storeu_ps(ch.acc + c0, a.lo);
    _mm256_storeu_ps(ch.acc + c0 + 8, a.hi);
  }
}

// Chord offsets in visiting order: 0, 1, -1, 2, -2, ...
std::vector<int> chord_order(int reach) {
  std::vector<int> order{0};
  for (int d = 1; d <= reach; ++d) order.insert(order.end(), {d, -d});
  return order;
}

}  // namespace

void cl_eval_rows(const PaddedField& field, const ClKernel& k, int r0, int r1, float* out,
                  bool simd) {
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  static const bool avx2 = __builtin_cpu_supports("avx2");
  const auto sweep = !simd    ? sweep_chord_generic
                     : avx512 ? sweep_chord_avx512
                     : avx2   ? sweep_chord_avx2
                              : sweep_chord_generic;
  // Column tiles keep the 2R + rows source rows of one tile (heights and both maxima) in L2.
  constexpr int kTileVectors = 16;
  const int cols = field.cols;
  const int vectors = (cols + kClBlock - 1) / kClBlock;
  std::vector<float> acc(static_cast<std::size_t>(kTileVectors) * kClBlock);
  const std::vector<int> order = chord_order(k.reach);
  const auto mid = static_cast<std::size_t>(k.reach);
  const float g00 = k.g[k.chord_start[mid] + static_cast<std::size_t>(k.half_width[mid])];
  for (int v0 = 0; v0 < vectors; v0 += kTileVectors) {
    const int tile_vectors = std::min(kTileVectors, vectors - v0);
    const int c0 = v0 * kClBlock;
    const int tile_cols = std::min(cols - c0, tile_vectors * kClBlock);
    for (int r = r0; r < r1; ++r) {
      // Start from the sample under the tip: always in reach, and a good first bound.
      const float* centre = field.row(r, 0) + c0;
      for (int c = 0; c < tile_vectors * kClBlock; ++c) acc[c] = centre[c] - g00;
      for (int dy : order) {
        const auto i = static_cast<std::size_t>(dy + k.reach);
        const std::size_t b0 = k.block_start[i];
        const std::size_t g0 = k.group_start[i];
        const Chord chord{field.row(r, dy) + c0,
                          field.max_row(r, dy) + c0,
                          field.group_max_row(r, dy) + c0,
                          k.g.data() + k.chord_start[i] + k.half_width[i],
                          k.block_first_dx.data() + b0,
                          k.block_end_dx.data() + b0,
                          k.block_min.data() + b0,
                          k.block_flat.data() + b0,
                          k.group_block.data() + g0,
                          k.group_first_dx.data() + g0,
                          k.group_min.data() + g0,
                          k.group_flat.data() + g0,
                          k.group_start[i + 1] - g0,
                          b0,
                          tile_vectors,
                          acc.data()};
        sweep(chord);
      }
      std::copy_n(acc.data(), tile_cols, out + static_cast<std::size_t>(r - r0) * cols + c0);
    }
  }
}

}  // namespace basso::cam::detail
