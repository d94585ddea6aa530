// The V-carve target on a grid (vcarve.h): scanline inside test and a nearest-segment transform.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "basso/cam/strategy/vcarve.h"
#include "vcarve_geometry.h"

namespace basso::cam {
namespace detail {
namespace {

// Even-odd crossing count of one loop for the ray from p towards +x.
bool crosses_odd(const std::vector<Point2>& loop, const Point2& p) {
  bool odd = false;
  for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const Point2 &a = loop[i], &b = loop[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x)
      odd = !odd;
  }
  return odd;
}

}  // namespace

bool inside_outline(const Outline& outline, const Point2& p) {
  bool odd = false;
  for (const auto& loop : outline.loops) odd ^= crosses_odd(loop, p);
  return odd;
}

std::vector<Segment2> oriented_segments(const Outline& outline) {
  std::vector<Segment2> out;
  for (std::size_t l = 0; l < outline.loops.size(); ++l) {
    const auto& loop = outline.loops[l];
    int depth = 0;  // loops enclosing this one (they do not cross, so one vertex decides)
    for (std::size_t k = 0; k < outline.loops.size(); ++k)
      if (k != l && crosses_odd(outline.loops[k], loop.front())) ++depth;
    const bool ccw = signed_area(loop) > 0;
    const bool reverse = (depth % 2 == 0) != ccw;  // outer loops CCW, holes CW
    const std::size_t n = loop.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point2& a = reverse ? loop[n - 1 - i] : loop[i];
      const Point2& b = reverse ? loop[(2 * n - 2 - i) % n] : loop[(i + 1) % n];
      out.push_back({a, b, static_cast<int>(l), static_cast<int>(i)});
    }
  }
  return out;
}

}  // namespace detail

namespace {

using detail::Segment2;

// Inside samples by scanlines (even-odd): each segment adds its crossing to the rows it spans.
std::vector<std::uint8_t> inside_samples(const std::vector<Segment2>& segs, const Heightfield& g) {
  std::vector<std::vector<double>> xs(static_cast<std::size_t>(g.rows));
  for (const auto& s : segs) {
    const double lo = std::min(s.a.y, s.b.y), hi = std::max(s.a.y, s.b.y);
    const int r0 = std::max(0, static_cast<int>(std::ceil((lo - g.origin_y_mm) / g.pitch_mm)));
    const int r1 =
        std::min(g.rows - 1, static_cast<int>(std::floor((hi - g.origin_y_mm) / g.pitch_mm)));
    for (int r = r0; r <= r1; ++r) {
      const double y = g.y_mm(r);
      if (!(y >= lo && y < hi)) continue;  // half-open: a vertex on the scanline counts once
      xs[static_cast<std::size_t>(r)].push_back(s.a.x +
                                                (y - s.a.y) * (s.b.x - s.a.x) / (s.b.y - s.a.y));
    }
  }
  std::vector<std::uint8_t> in(g.size(), 0);
  for (int r = 0; r < g.rows; ++r) {
    auto& row = xs[static_cast<std::size_t>(r)];
    std::sort(row.begin(), row.end());
    for (std::size_t k = 0; k + 1 < row.size(); k += 2) {
      const int c0 =
          std::max(0, static_cast<int>(std::ceil((row[k] - g.origin_x_mm) / g.pitch_mm)));
      const int c1 = std::min(
          g.cols - 1, static_cast<int>(std::floor((row[k + 1] - g.origin_x_mm) / g.pitch_mm)));
      for (int c = c0; c <= c1; ++c) in[g.index(r, c)] = 1;
    }
  }
  return in;
}

// Distance from every sample to the outline: exact for samples within two pitches of a segment
// (seeded), then nearest-segment labels propagated by two raster sweeps (Danielsson 1980's
// vector propagation, with the candidates' exact distances instead of vectors).
std::vector<double> outline_distance(const std::vector<Segment2>& segs, const Heightfield& g) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(g.size(), inf);
  std::vector<int> label(g.size(), -1);
  const auto offer = [&](int r, int c, int k) {
    const std::size_t i = g.index(r, c);
    const double v =
        detail::segment_distance({g.x_mm(c), g.y_mm(r)}, segs[static_cast<std::size_t>(k)].a,
                                 segs[static_cast<std::size_t>(k)].b);
    if (v < d[i]) d[i] = v, label[i] = k;
  };
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const auto& s = segs[k];
    const int n =
        static_cast<int>(std::ceil(std::hypot(s.b.x - s.a.x, s.b.y - s.a.y) / g.pitch_mm)) + 1;
    for (int j = 0; j <= n; ++j) {
      const double x = s.a.x + (s.b.x - s.a.x) * j / n, y = s.a.y + (s.b.y - s.a.y) * j / n;
      const int c = static_cast<int>(std::lround((x - g.origin_x_mm) / g.pitch_mm));
      const int r = static_cast<int>(std::lround((y - g.origin_y_mm) / g.pitch_mm));
      for (int rr = std::max(0, r - 2); rr <= std::min(g.rows - 1, r + 2); ++rr)
        for (int cc = std::max(0, c - 2); cc <= std::min(g.cols - 1, c + 2); ++cc)
          offer(rr, cc, static_cast<int>(k));
    }
  }
  const auto take = [&](int r, int c, int rn, int cn) {
    if (rn < 0 || cn < 0 || rn >= g.rows || cn >= g.cols) return;
    const int k = label[g.index(rn, cn)];
    if (k >= 0 && k != label[g.index(r, c)]) offer(r, c, k);
  };
  for (int sweep = 0; sweep < 2; ++sweep) {
    for (int r = 0; r < g.rows; ++r) {
      for (int c = 0; c < g.cols; ++c)
        take(r, c, r - 1, c - 1), take(r, c, r - 1, c), take(r, c, r - 1, c + 1),
            take(r, c, r, c - 1);
      for (int c = g.cols - 1; c >= 0; --c) take(r, c, r, c + 1);
    }
    for (int r = g.rows - 1; r >= 0; --r) {
      for (int c = g.cols - 1; c >= 0; --c)
        take(r, c, r + 1, c + 1), take(r, c, r + 1, c), take(r, c, r + 1, c - 1),
            take(r, c, r, c + 1);
      for (int c = 0; c < g.cols; ++c) take(r, c, r, c - 1);
    }
  }
  return d;
}

}  // namespace

double vcarve_max_half_width_mm(const Tool& vbit, const VcarveOptions& options) {
  const double t = std::tan(vbit.included_angle_deg * std::numbers::pi / 360.0);
  const double r = vbit.radius_mm();
  return options.max_depth_mm > 0 ? std::min(r, options.max_depth_mm * t) : r;
}

Result<Heightfield> vcarve_target(const Outline& outline, const Tool& vbit,
                                  const VcarveOptions& options) {
  if (auto ok = check_outline(outline); !ok) return std::unexpected(ok.error());
  if (!std::isfinite(options.pitch_mm) || options.pitch_mm <= 0)
    return fail(ErrorCode::invalid_argument, "V-carve pitch_mm must be > 0");
  if (vbit.kind != ToolKind::vbit)
    return fail(ErrorCode::invalid_argument, "V-carving needs a V-bit");
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (const auto& loop : outline.loops)
    for (const Point2& p : loop)
      lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y),
      hi_y = std::max(hi_y, p.y);
  const double p = options.pitch_mm;
  const double cols = std::ceil((hi_x - lo_x) / p) + 3, rows = std::ceil((hi_y - lo_y) / p) + 3;
  if (rows * cols > 4e8)
    return fail(ErrorCode::too_large,
                "the V-carve target grid would exceed 400 M samples; raise pitch_mm");
  Heightfield g(static_cast<int>(rows), static_cast<int>(cols), p, 0.0f);
  g.origin_x_mm = lo_x - p, g.origin_y_mm = lo_y - p;
  const auto segs = detail::oriented_segments(outline);
  g.mask = inside_samples(segs, g);
  const auto d = outline_distance(segs, g);
  const double t = std::tan(vbit.included_angle_deg * std::numbers::pi / 360.0);
  const double r_max = vcarve_max_half_width_mm(vbit, options);
  for (std::size_t i = 0; i < g.size(); ++i)
    g.heights[i] = g.mask[i] ? static_cast<float>(-std::min(d[i], r_max) / t) : 0.0f;
  return g;
}

}  // namespace basso::cam
