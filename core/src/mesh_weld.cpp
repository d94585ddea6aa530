// The welds of clean_mesh (mesh_weld.h). Both file the points into buckets by a stable parallel
// counting sort (so every bucket lists its points in increasing index), then answer each point
// from its buckets alone, in parallel:
//  - exact: a point's representative is the first point of its bucket with the same bits; the
//    representatives, counted in index order (a parallel prefix sum), number the unique points.
//  - tolerance: buckets are cells 8·tol wide (a point needs a neighbouring cell along an axis only
//    when it lies within tol of that face, 1/4 of the time, not always); each point finds the
//    smallest j < i within tol, kept or not, in parallel; then one serial pass in index order
//    settles which points are kept — a point whose nearest-earlier candidate is kept merges into
//    it, and the rare point whose candidate was itself merged rescans its cells for a kept one.
#include "mesh_weld.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "basso/base/parallel.h"
#include "mesh_hash.h"

namespace basso::mesh_detail {
namespace {

constexpr std::uint32_t kNone = 0xFFFFFFFFu;

// Sorts 0..n-1 by key(i) in [0, buckets), stably: bucket b is order[start[b] .. start[b + 1]).
// Each worker counts its band of points, then writes them after the earlier bands' points.
template <class Key>
void bucket_sort(int n, std::size_t buckets, const Key& key, std::vector<std::uint32_t>& start,
                 std::vector<std::uint32_t>& order) {
  const ParallelOptions bands{.min_items_per_worker = 1 << 16};
  const auto workers = static_cast<std::size_t>(parallel_workers(n, bands));
  std::vector<std::uint32_t> count(workers * buckets, 0);
  parallel_for(
      n,
      [&](int begin, int end, int w) {
        std::uint32_t* c = count.data() + static_cast<std::size_t>(w) * buckets;
        for (int i = begin; i < end; ++i) ++c[key(i)];
      },
      bands);
  start.assign(buckets + 1, 0);
  std::uint32_t at = 0;
  for (std::size_t b = 0; b < buckets; ++b) {
    start[b] = at;
    for (std::size_t w = 0; w < workers; ++w) {
      const std::uint32_t c = count[w * buckets + b];
      count[w * buckets + b] = at;
      at += c;
    }
  }
  start[buckets] = at;
  order.resize(static_cast<std::size_t>(n));
  parallel_for(
      n,
      [&](int begin, int end, int w) {
        std::uint32_t* fill = count.data() + static_cast<std::size_t>(w) * buckets;
        for (int i = begin; i < end; ++i) order[fill[key(i)]++] = static_cast<std::uint32_t>(i);
      },
      bands);
}

std::uint64_t bits_hash(const Vec3f& v) {
  std::uint32_t b[3];
  for (int k = 0; k < 3; ++k) b[k] = std::bit_cast<std::uint32_t>(v[k] == 0.0f ? 0.0f : v[k]);
  return mix64((std::uint64_t(b[0]) << 32 | b[1]) ^ mix64(b[2]));
}
bool same(const Vec3f& a, const Vec3f& b) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }

}  // namespace

void weld_exact(const std::vector<Vec3f>& in, std::vector<Vec3f>& unique,
                std::vector<std::uint32_t>& remap) {
  const int n = static_cast<int>(in.size());
  // About 2 048 corners (~340 distinct points) per bucket: its table stays in the L1/L2 cache.
  const int bits = std::clamp(static_cast<int>(std::bit_width(in.size() / 2048)), 0, 14);
  const std::size_t buckets = std::size_t{1} << bits;
  auto bucket = [&](int i) {
    return bits == 0 ? 0 : static_cast<std::size_t>(bits_hash(in[std::size_t(i)]) >> (64 - bits));
  };
  std::vector<std::uint32_t> start, order;
  bucket_sort(n, buckets, bucket, start, order);
  remap.resize(in.size());  // first the representative corner of each corner
  parallel_for(static_cast<int>(buckets),
               [&](int begin, int end, int) {
                 std::vector<std::uint32_t> slots;
                 for (int b = begin; b < end; ++b) {
                   const std::uint32_t* first = order.data() + start[std::size_t(b)];
                   const std::uint32_t* last = order.data() + start[std::size_t(b) + 1];
                   const std::size_t size = table_size_for(static_cast<std::size_t>(last - first));
                   slots.assign(size, kNone);
                   for (const std::uint32_t* q = first; q != last; ++q) {
                     std::size_t s = bits_hash(in[*q]) & (size - 1);
                     while (slots[s] != kNone && !same(in[slots[s]], in[*q]))
                       s = (s + 1) & (size - 1);
                     if (slots[s] == kNone) slots[s] = *q;
                     remap[*q] = slots[s];
                   }
                 }
               },
               {.chunk = 16});
  // Number the representatives in index order: per band counts, then offsets.
  const ParallelOptions bands{.min_items_per_worker = 1 << 16};
  std::vector<std::uint32_t> firsts(static_cast<std::size_t>(parallel_workers(n, bands)) + 1, 0);
  parallel_for(
      n,
      [&](int begin, int end, int w) {
        std::uint32_t c = 0;
        for (int i = begin; i < end; ++i) c += remap[std::size_t(i)] == std::uint32_t(i);
        firsts[std::size_t(w) + 1] = c;
      },
      bands);
  for (std::size_t w = 1; w < firsts.size(); ++w) firsts[w] += firsts[w - 1];
  unique.resize(firsts.back());
  std::vector<std::uint32_t> id(in.size());
  parallel_for(
      n,
      [&](int begin, int end, int w) {
        std::uint32_t next = firsts[std::size_t(w)];
        for (int i = begin; i < end; ++i)
          if (remap[std::size_t(i)] == std::uint32_t(i)) {
            unique[next] = in[std::size_t(i)];
            id[std::size_t(i)] = next++;
          }
      },
      bands);
  parallel_for(
      n,
      [&](int begin, int end, int) {
        for (int i = begin; i < end; ++i) remap[std::size_t(i)] = id[remap[std::size_t(i)]];
      },
      bands);
}

void weld_tolerance(const std::vector<Vec3f>& v, const Box3& box, double tol,
                    std::vector<std::uint32_t>& remap) {
  const int n = static_cast<int>(v.size());
  constexpr double kCells = 8;  // cell size in units of tol
  const double cell = kCells * tol, near_face = 1 / kCells + 1e-9;
  const std::size_t size = table_size_for(v.size() / 8);  // 2–4 points per bucket
  auto bucket_of = [&](std::int64_t cx, std::int64_t cy, std::int64_t cz) {
    return mix64(static_cast<std::uint64_t>(cx) * 0x9E3779B97F4A7C15ull ^
                 mix64(static_cast<std::uint64_t>(cy)) ^ (static_cast<std::uint64_t>(cz) << 21)) &
           (size - 1);
  };
  struct Cells {
    std::int64_t c[3], lo[3], hi[3];
  };
  auto cells = [&](std::size_t i) {
    Cells s;
    for (int k = 0; k < 3; ++k) {
      const double g = (double(v[i][k]) - box.min[k]) / cell;
      s.c[k] = static_cast<std::int64_t>(std::floor(g));
      const double f = g - double(s.c[k]);
      s.lo[k] = f < near_face ? -1 : 0;
      s.hi[k] = f > 1 - near_face ? 1 : 0;
    }
    return s;
  };
  std::vector<std::uint32_t> start, order;
  bucket_sort(
      n, size,
      [&](int i) {
        const Cells s = cells(std::size_t(i));
        return bucket_of(s.c[0], s.c[1], s.c[2]);
      },
      start, order);
  // The smallest j < i within tol for which accept(j) holds, kNone if none.
  auto earliest = [&](std::size_t i, const auto& accept) {
    const Cells s = cells(i);
    std::uint32_t found = kNone;
    for (std::int64_t dx = s.lo[0]; dx <= s.hi[0]; ++dx)
      for (std::int64_t dy = s.lo[1]; dy <= s.hi[1]; ++dy)
        for (std::int64_t dz = s.lo[2]; dz <= s.hi[2]; ++dz) {
          const std::size_t b = bucket_of(s.c[0] + dx, s.c[1] + dy, s.c[2] + dz);
          for (std::uint32_t q = start[b];
               q < start[b + 1] && order[q] < std::min<std::size_t>(i, found); ++q) {
            const std::uint32_t j = order[q];
            double d2 = 0;
            for (int k = 0; k < 3; ++k)
              d2 += (double(v[i][k]) - v[j][k]) * (double(v[i][k]) - v[j][k]);
            if (d2 <= tol * tol && accept(j)) found = j;
          }
        }
    return found;
  };
  remap.resize(v.size());
  parallel_for(n,
               [&](int begin, int end, int) {
                 for (int i = begin; i < end; ++i)
                   remap[std::size_t(i)] =
                       earliest(std::size_t(i), [](std::uint32_t) { return true; });
               },
               {.min_items_per_worker = 1 << 14});
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::uint32_t& r = remap[i];
    if (r != kNone && remap[r] != r)  // the candidate merged into an earlier point itself
      r = earliest(i, [&](std::uint32_t j) { return remap[j] == j; });
    if (r == kNone) r = static_cast<std::uint32_t>(i);
  }
}

}  // namespace basso::mesh_detail
