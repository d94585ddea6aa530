// The welds of clean_mesh (mesh_weld.h). Both file the points into buckets by a stable parallel
// counting sort (so every bucket lists its points in increasing index), then answer each point
// from its buckets alone, in parallel:
//  - exact: a point's representative is the first point of its bucket with the same bits; the
//    representatives, counted in index order (a parallel prefix sum), number the unique points.
//  - tolerance: buckets are cells c·tol wide, c in [8, 64] (a point needs a neighbouring cell
//    along an axis only when it lies within tol of that face, 2/c of the time); each point finds
//    the smallest j < i within tol, kept or not, in parallel; then one serial pass in index order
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

// The points 0..n-1 sorted by key(i) in [0, buckets), stably: bucket b is order[start[b] ..
// start[b + 1]), and sorted[q] = points[order[q]] (a bucket's points side by side in memory).
struct Buckets {
  std::vector<std::uint32_t> start, order;
  std::vector<Vec3f> sorted;
};

// Each worker counts its band of points, then writes them after the earlier bands' points.
template <class Key>
Buckets bucket_sort(const std::vector<Vec3f>& points, std::size_t buckets, const Key& key) {
  const int n = static_cast<int>(points.size());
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
  Buckets out;
  out.start.assign(buckets + 1, 0);
  std::uint32_t at = 0;
  for (std::size_t b = 0; b < buckets; ++b) {
    out.start[b] = at;
    for (std::size_t w = 0; w < workers; ++w) {
      const std::uint32_t c = count[w * buckets + b];
      count[w * buckets + b] = at;
      at += c;
    }
  }
  out.start[buckets] = at;
  out.order.resize(points.size());
  out.sorted.resize(points.size());
  parallel_for(
      n,
      [&](int begin, int end, int w) {
        std::uint32_t* fill = count.data() + static_cast<std::size_t>(w) * buckets;
        for (int i = begin; i < end; ++i) {
          const std::uint32_t q = fill[key(i)]++;
          out.order[q] = static_cast<std::uint32_t>(i);
          out.sorted[q] = points[std::size_t(i)];
        }
      },
      bands);
  return out;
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
  const Buckets sort = bucket_sort(in, buckets, bucket);
  remap.resize(in.size());  // first the representative corner of each corner
  parallel_for(static_cast<int>(buckets),
               [&](int begin, int end, int) {
                 std::vector<std::uint32_t> slots;  // positions q in the bucket
                 for (int b = begin; b < end; ++b) {
                   const std::uint32_t first = sort.start[std::size_t(b)];
                   const std::uint32_t last = sort.start[std::size_t(b) + 1];
                   const std::size_t size = table_size_for(last - first);
                   slots.assign(size, kNone);
                   for (std::uint32_t q = first; q != last; ++q) {
                     const Vec3f& p = sort.sorted[q];
                     std::size_t s = bits_hash(p) & (size - 1);
                     while (slots[s] != kNone && !same(sort.sorted[slots[s]], p))
                       s = (s + 1) & (size - 1);
                     if (slots[s] == kNone) slots[s] = q;
                     remap[sort.order[q]] = sort.order[slots[s]];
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
  // Cell size in units of tol: wide (up to 64) while the points are far apart compared with tol
  // (spacing ~ diagonal / √n on a surface), so few points lie near a face, but never under 8.
  const double spacing = box.diagonal() / std::sqrt(std::max(1.0, double(v.size())));
  const double cells_per_tol = std::clamp(spacing / (4 * tol), 8.0, 64.0);
  const double cell = cells_per_tol * tol, near_face = 1 / cells_per_tol + 1e-9;
  const std::size_t size = table_size_for(v.size() / 2);  // 1/2–1 point per bucket
  auto bucket_of = [&](std::int64_t cx, std::int64_t cy, std::int64_t cz) {
    return mix64(static_cast<std::uint64_t>(cx) * 0x9E3779B97F4A7C15ull ^
                 mix64(static_cast<std::uint64_t>(cy)) ^ (static_cast<std::uint64_t>(cz) << 21)) &
           (size - 1);
  };
  struct Cells {
    std::int64_t c[3], lo[3], hi[3];
  };
  auto cells = [&](const Vec3f& p) {
    Cells s;
    for (int k = 0; k < 3; ++k) {
      // Clamped so the cell index fits (a tolerance 1e-300 of the diagonal would overflow it).
      const double g = std::clamp((double(p[k]) - box.min[k]) / cell, -0x1p62, 0x1p62);
      s.c[k] = static_cast<std::int64_t>(std::floor(g));
      const double f = g - double(s.c[k]);
      s.lo[k] = f < near_face ? -1 : 0;
      s.hi[k] = f > 1 - near_face ? 1 : 0;
    }
    return s;
  };
  const Buckets sort = bucket_sort(v, size, [&](int i) {
    const Cells s = cells(v[std::size_t(i)]);
    return bucket_of(s.c[0], s.c[1], s.c[2]);
  });
  const std::vector<std::uint32_t>& start = sort.start;
  const std::vector<std::uint32_t>& order = sort.order;
  // The smallest j < i within tol for which accept(j) holds, kNone if none.
  auto earliest = [&](std::size_t i, const Vec3f& at, const auto& accept) {
    const Cells s = cells(at);
    std::uint32_t found = kNone;
    for (std::int64_t dx = s.lo[0]; dx <= s.hi[0]; ++dx)
      for (std::int64_t dy = s.lo[1]; dy <= s.hi[1]; ++dy)
        for (std::int64_t dz = s.lo[2]; dz <= s.hi[2]; ++dz) {
          const std::size_t b = bucket_of(s.c[0] + dx, s.c[1] + dy, s.c[2] + dz);
          for (std::uint32_t q = start[b];
               q < start[b + 1] && order[q] < std::min<std::size_t>(i, found); ++q) {
            const std::uint32_t j = order[q];
            const Vec3f& p = sort.sorted[q];
            double d2 = 0;
            for (int k = 0; k < 3; ++k) d2 += (double(at[k]) - p[k]) * (double(at[k]) - p[k]);
            if (d2 <= tol * tol && accept(j)) found = j;
          }
        }
    return found;
  };
  remap.resize(v.size());
  // In bucket order: a point's own cell is the bucket at hand, already in the cache.
  parallel_for(
      n,
      [&](int begin, int end, int) {
        for (auto q = static_cast<std::uint32_t>(begin); q < static_cast<std::uint32_t>(end); ++q)
          remap[order[q]] = earliest(order[q], sort.sorted[q], [](std::uint32_t) { return true; });
      },
      {.min_items_per_worker = 1 << 14});
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::uint32_t& r = remap[i];
    if (r != kNone && remap[r] != r)  // the candidate merged into an earlier point itself
      r = earliest(i, v[i], [&](std::uint32_t j) { return remap[j] == j; });
    if (r == kNone) r = static_cast<std::uint32_t>(i);
  }
}

}  // namespace basso::mesh_detail
