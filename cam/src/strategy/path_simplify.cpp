#include "basso/cam/strategy/path_simplify.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

namespace basso::cam {

std::vector<int> simplify_above_floor(std::span<const double> s, std::span<const double> z,
                                      double tolerance_mm) {
  const int n = static_cast<int>(std::min(s.size(), z.size()));
  std::vector<int> kept;
  if (n == 0) return kept;
  kept.push_back(0);
  const double tol = std::max(0.0, tolerance_mm);
  int anchor = 0;
  while (anchor < n - 1) {
    // Slope window [lo, hi] allowed by the samples strictly between the anchor and the candidate.
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    int end = anchor + 1;
    for (int k = anchor + 1; k < n; ++k) {
      const double ds = s[k] - s[anchor];
      const double slope = (z[k] - z[anchor]) / ds;
      // The segment anchor→k is valid (slack: 1e-12 mm at any sample, far below G-code resolution).
      const double slack = 1e-12 / ds;
      if (slope >= lo - slack && slope <= hi + slack) end = k;
      lo = std::max(lo, slope);
      hi = std::min(hi, (z[k] + tol - z[anchor]) / ds);
      if (lo > hi) break;  // no later sample can end a valid segment
    }
    kept.push_back(end);
    anchor = end;
  }
  return kept;
}

namespace {

// A convex polygon in the (u, m) plane of one segment: u = the polyline's height at the segment's
// first sample, m = its slope. Half-planes clip it (Sutherland-Hodgman on a convex polygon).
struct SlopePolygon {
  struct V {
    double u, m;
  };
  std::vector<V> v;

  // Keeps the part where u + m * d >= c (sign = +1) or u + m * d <= c (sign = -1), written to
  // `out` (cleared first).
  void clip(double d, double c, double sign, SlopePolygon& out) const {
    std::vector<V>& scratch = out.v;
    scratch.clear();
    const auto f = [&](const V& p) { return sign * (p.u + p.m * d - c); };
    for (std::size_t i = 0, n = v.size(); i < n; ++i) {
      const V& a = v[i];
      const V& b = v[i + 1 == n ? 0 : i + 1];
      const double fa = f(a), fb = f(b);
      if (fa >= 0) scratch.push_back(a);
      if ((fa >= 0) != (fb >= 0)) {
        const double t = fa / (fa - fb);
        scratch.push_back({a.u + t * (b.u - a.u), a.m + t * (b.m - a.m)});
      }
    }
  }
  // Range of u + m * d over the polygon (the heights its lines reach at distance d).
  std::pair<double, double> range(double d) const {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const V& p : v) lo = std::min(lo, p.u + p.m * d), hi = std::max(hi, p.u + p.m * d);
    return {lo, hi};
  }
  // The middle of the slopes m with (h - m * d, m) in the polygon, i.e. lines through height h at
  // distance d; returns that line's (u, m). h must lie in range(d).
  static V through(std::span<const V> v, double h, double d) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0, n = v.size(); i < n; ++i) {  // where u = h - m d crosses the edges
      const V& a = v[i];
      const V& b = v[i + 1 == n ? 0 : i + 1];
      const double fa = a.u + a.m * d - h, fb = b.u + b.m * d - h;
      if (fa == 0) lo = std::min(lo, a.m), hi = std::max(hi, a.m);
      if ((fa < 0) != (fb < 0) && fa != fb) {
        const double m = a.m + fa / (fa - fb) * (b.m - a.m);
        lo = std::min(lo, m), hi = std::max(hi, m);
      }
    }
    if (!(lo <= hi)) {  // h at the rim up to rounding: the nearest vertex's slope
      const auto nearest = std::min_element(v.begin(), v.end(), [&](const V& a, const V& b) {
        return std::abs(a.u + a.m * d - h) < std::abs(b.u + b.m * d - h);
      });
      lo = hi = nearest->m;
    }
    const double m = 0.5 * (lo + hi);
    return {h - m * d, m};
  }
};

}  // namespace

std::vector<BandVertex> simplify_in_band(std::span<const double> s, std::span<const double> z,
                                         double tolerance_mm) {
  const int n = static_cast<int>(std::min(s.size(), z.size()));
  std::vector<BandVertex> out;
  if (n == 0) return out;
  const double tol = std::max(0.0, tolerance_mm);
  // Rounding slack of the upper bounds only: no sample is ever crossed below its band.
  constexpr double kSlack = 1e-12;
  constexpr double kSteep = 1e9;  // slope bound of the initial polygon (mm/mm)
  struct Piece {
    int anchor, end;
    std::size_t first, count;  // its polygon: vertices[first, first + count)
  };
  std::vector<Piece> pieces;
  std::vector<SlopePolygon::V> vertices;  // every piece's polygon, one after another
  SlopePolygon poly, once, twice;         // the current polygon and two clipping buffers
  int anchor = 0;
  double start_lo = z[0], start_hi = z[0] + tol;  // heights allowed at the anchor
  while (anchor < n - 1) {
    poly.v = {{start_lo, -kSteep}, {start_hi, -kSteep}, {start_hi, kSteep}, {start_lo, kSteep}};
    int end = anchor;
    for (int k = anchor + 1; k < n; ++k) {
      const double d = s[k] - s[anchor];
      poly.clip(d, z[k], +1, once);
      if (once.v.empty()) break;
      once.clip(d, z[k] + tol + kSlack, -1, twice);
      if (twice.v.empty()) break;
      std::swap(poly, twice);
      end = k;
    }
    if (end == anchor) {  // rounding emptied even one step: take the plain step to the band floor
      const double d = s[anchor + 1] - s[anchor], u = 0.5 * (start_lo + start_hi);
      poly.v = {{u, (z[anchor + 1] - u) / d}};
      end = anchor + 1;
    }
    const auto [lo, hi] = poly.range(s[end] - s[anchor]);
    start_lo = std::max(z[end], lo), start_hi = std::min(z[end] + tol, hi);
    if (start_lo > start_hi)
      start_lo = start_hi = std::clamp(0.5 * (lo + hi), z[end], z[end] + tol);
    pieces.push_back({anchor, end, vertices.size(), poly.v.size()});
    vertices.insert(vertices.end(), poly.v.begin(), poly.v.end());
    anchor = end;
  }
  // Heights, from the last vertex back: each piece's line through its chosen end height, in the
  // middle of the slopes its polygon allows; its start height then lies in the previous end range.
  std::vector<BandVertex> rev;
  double h = n > 1 ? 0.5 * (start_lo + start_hi) : z[0];
  rev.push_back({n - 1, h});
  for (auto it = pieces.rbegin(); it != pieces.rend(); ++it) {
    h = SlopePolygon::through(std::span(vertices).subspan(it->first, it->count), h,
                              s[it->end] - s[it->anchor])
            .u;
    h = std::clamp(h, z[it->anchor], z[it->anchor] + tol);
    rev.push_back({it->anchor, h});
  }
  out.assign(rev.rbegin(), rev.rend());
  return out;
}

}  // namespace basso::cam
