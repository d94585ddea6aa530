#include "cl/cl_kernel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "basso/cam/cl/cl_map.h"

namespace basso::cam {

// h_s of cl_map.h: the lower boundary of (cutter ⊕ ball of radius s), measured from its lowest
// point. For each rho the ball around the profile point (rho, h(rho)) reaches down to
// h(rho) - sqrt(s^2 - (r - rho)^2) at radius r (the nearest cutter point to the axis-plane line at
// radius r lies in the same half-plane, so a 2-D section is enough). Every profile here is convex,
// so the bracket is convex in rho and golden-section search finds its minimum to double precision.
double offset_profile(const Tool& tool, double s, double r) {
  const double R = tool.radius_mm();
  if (!(s > 0.0)) return tool.profile(std::clamp(r, 0.0, R));
  r = std::clamp(r, 0.0, R + s);
  const auto bracket = [&](double rho) {
    const double d = r - rho;
    return tool.profile(rho) - std::sqrt(std::max(0.0, s * s - d * d));
  };
  double lo = std::max(0.0, r - s);
  double hi = std::min(R, r + s);
  lo = std::min(lo, hi);  // r = R + s rounds either way
  constexpr double kInvPhi = 0.6180339887498949;
  double x1 = hi - kInvPhi * (hi - lo);
  double x2 = lo + kInvPhi * (hi - lo);
  double f1 = bracket(x1);
  double f2 = bracket(x2);
  for (int i = 0; i < 90 && hi - lo > 1e-13; ++i) {
    if (f1 <= f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - kInvPhi * (hi - lo), f1 = bracket(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + kInvPhi * (hi - lo), f2 = bracket(x2);
    }
  }
  const double best = std::min({f1, f2, bracket(lo), bracket(hi)});
  return s + best;
}

namespace detail {

int cl_reach(double radius_mm, double pitch_mm) {
  return static_cast<int>(std::floor((radius_mm + 1e-9) / pitch_mm));
}

namespace {

bool inside_disc(long long n, double pitch, double reach_mm) {
  return pitch * std::sqrt(static_cast<double>(n)) <= reach_mm + 1e-9;
}

float g_at(const ClKernel& k, std::size_t chord, int dx) {
  return k.g[k.chord_start[chord] + static_cast<std::size_t>(dx + k.half_width[chord])];
}

void add_groups(ClKernel& k) {
  const std::size_t chords = k.half_width.size();
  k.group_start.assign(chords + 1, 0);
  for (std::size_t i = 0; i < chords; ++i) {
    k.group_start[i] = k.group_min.size();
    for (std::size_t b = k.block_start[i]; b < k.block_start[i + 1]; b += kClGroupBlocks) {
      const std::size_t e = std::min(b + kClGroupBlocks, k.block_start[i + 1]);
      const float lo = *std::min_element(k.block_min.begin() + b, k.block_min.begin() + e);
      // A group is flat when g is constant over kClGroup dx that cover its blocks: the last,
      // shorter group of a long chord is moved left to end at w (overlap is harmless for a max).
      const int w = k.half_width[i];
      const int end = k.block_end_dx[e - 1];
      const int first = std::min(k.block_first_dx[b], end - kClGroup);
      bool flat = first >= -w;
      for (int dx = first; flat && dx < end; ++dx) flat = g_at(k, i, dx) == lo;
      k.group_block.push_back(b);
      k.group_first_dx.push_back(flat ? first : k.block_first_dx[b]);
      k.group_min.push_back(lo);
      k.group_flat.push_back(flat ? 1 : 0);
    }
  }
  k.group_start[chords] = k.group_min.size();
  k.group_block.push_back(k.block_min.size());
}

std::shared_ptr<const ClKernel> build(const Tool& tool, double pitch, double s) {
  auto k = std::make_shared<ClKernel>();
  const double reach_mm = tool.radius_mm() + s;
  const int P = cl_reach(reach_mm, pitch);
  k->reach = P;
  // g depends on n = dx^2 + dy^2 only: evaluate each distinct n once.
  const std::size_t n_max = static_cast<std::size_t>(P + 1) * static_cast<std::size_t>(P + 1);
  std::vector<float> by_n(n_max, std::numeric_limits<float>::quiet_NaN());
  const auto g_of = [&](long long n) {
    float& v = by_n[static_cast<std::size_t>(n)];
    if (std::isnan(v)) {
      const double d = std::min(pitch * std::sqrt(static_cast<double>(n)), reach_mm);
      v = static_cast<float>(offset_profile(tool, s, d) - s);
    }
    return v;
  };
  k->half_width.assign(static_cast<std::size_t>(2 * P + 1), -1);
  k->chord_start.assign(static_cast<std::size_t>(2 * P + 1), 0);
  k->block_start.assign(static_cast<std::size_t>(2 * P + 2), 0);
  for (int dy = -P; dy <= P; ++dy) {
    const auto i = static_cast<std::size_t>(dy + P);
    int w = -1;
    while (w + 1 <= P && inside_disc(1LL * (w + 1) * (w + 1) + 1LL * dy * dy, pitch, reach_mm)) ++w;
    k->half_width[i] = w;
    k->chord_start[i] = k->g.size();
    k->block_start[i] = k->block_min.size();
    for (int dx = -w; dx <= w; ++dx) k->g.push_back(g_of(1LL * dx * dx + 1LL * dy * dy));
    for (int first = -w; first <= w; first += kClBlock) {
      if (first + kClBlock > w + 1) first = std::max(-w, w + 1 - kClBlock);  // last block: full
      const int end = std::min(first + kClBlock, w + 1);
      const float* row = k->g.data() + k->chord_start[i] + (first + w);
      const auto [lo, hi] = std::minmax_element(row, row + (end - first));
      k->block_first_dx.push_back(first);
      k->block_end_dx.push_back(end);
      k->block_min.push_back(*lo);
      k->block_flat.push_back(end - first == kClBlock && *lo == *hi ? 1 : 0);
      if (end == w + 1) break;
    }
  }
  k->block_start[static_cast<std::size_t>(2 * P + 1)] = k->block_min.size();
  add_groups(*k);
  return k;
}

struct CacheEntry {
  Tool tool;
  double pitch = 0.0;
  double stock = 0.0;
  std::shared_ptr<const ClKernel> kernel;
};

}  // namespace

std::shared_ptr<const ClKernel> cl_kernel(const Tool& tool, double pitch_mm, double stock_mm) {
  static std::mutex mutex;
  static std::vector<CacheEntry> cache;  // most recent last; a handful of tools per job
  {
    std::lock_guard lock(mutex);
    for (const CacheEntry& e : cache)
      if (e.pitch == pitch_mm && e.stock == stock_mm && e.tool == tool) return e.kernel;
  }
  auto kernel = build(tool, pitch_mm, stock_mm);
  std::lock_guard lock(mutex);
  if (cache.size() >= 8) cache.erase(cache.begin());
  cache.push_back({tool, pitch_mm, stock_mm, kernel});
  return kernel;
}

}  // namespace detail
}  // namespace basso::cam
