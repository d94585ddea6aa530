// The interior medial axis from Boost.Polygon's Voronoi diagram of segments (medial_axis.h).
#include "medial_axis.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <boost/polygon/point_data.hpp>
#include <boost/polygon/segment_data.hpp>
#include <boost/polygon/voronoi.hpp>

namespace basso::cam::detail {
namespace {

namespace bp = boost::polygon;
using Diagram = bp::voronoi_diagram<double>;
using Edge = Diagram::edge_type;

// Segments on Boost's integer grid, with each one's neighbours along its loop.
struct Quantised {
  std::vector<bp::segment_data<int>> input;
  std::vector<Segment2> seg;               // the same segments back in mm
  std::vector<std::size_t> prev, next;     // neighbours along the loop
  double scale = 1.0, cx = 0.0, cy = 0.0;  // grid = (mm - c) * scale
};

Result<Quantised> quantise(const std::vector<Segment2>& segments) {
  Quantised q;
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (const auto& s : segments)
    for (const Point2& p : {s.a, s.b})
      lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y),
      hi_y = std::max(hi_y, p.y);
  const double span = std::max(hi_x - lo_x, hi_y - lo_y);
  if (span > 2e5) return fail(ErrorCode::too_large, "the outline spans more than 200 m");
  q.cx = (lo_x + hi_x) / 2, q.cy = (lo_y + hi_y) / 2;
  q.scale =
      std::min(1e4, 1e9 / std::max(span, 1e-9));  // |grid| < 2^30: Boost's predicates stay exact
  const auto grid = [&](const Point2& p) {
    return bp::point_data<int>(static_cast<int>(std::lround((p.x - q.cx) * q.scale)),
                               static_cast<int>(std::lround((p.y - q.cy) * q.scale)));
  };
  const auto back = [&](const bp::point_data<int>& g) {
    return Point2{g.x() / q.scale + q.cx, g.y() / q.scale + q.cy};
  };
  // Loop by loop (segments arrive in loop order), dropping segments that vanish on the grid.
  for (std::size_t b = 0; b < segments.size();) {
    std::size_t e = b;
    while (e < segments.size() && segments[e].loop == segments[b].loop) ++e;
    const std::size_t first = q.input.size();
    for (std::size_t k = b; k < e; ++k) {
      const auto g0 = grid(segments[k].a), g1 = grid(segments[k].b);
      if (g0 == g1) continue;
      q.input.emplace_back(g0, g1);
      q.seg.push_back({back(g0), back(g1), segments[k].loop, static_cast<int>(k - b)});
    }
    const std::size_t n = q.input.size() - first;
    for (std::size_t k = 0; k < n; ++k) {
      q.prev.push_back(first + (k + n - 1) % n);
      q.next.push_back(first + (k + 1) % n);
    }
    b = e;
  }
  return q;
}

// The site of a Voronoi cell: a whole segment or one of its end points.
struct Site {
  bool point = false;
  Point2 p;         // the point (point sites)
  std::size_t seg;  // the segment (segment sites) or the one the point starts/ends
  bool start = true;
};

Site site_of(const Diagram::cell_type& cell, const Quantised& q) {
  const std::size_t k = cell.source_index();
  if (cell.contains_segment()) return {false, {}, k, true};
  const bool start = cell.source_category() == bp::SOURCE_CATEGORY_SEGMENT_START_POINT;
  return {true, start ? q.seg[k].a : q.seg[k].b, k, start};
}

double clearance(const Site& s, const Quantised& q, double x, double y) {
  if (s.point) return std::hypot(x - s.p.x, y - s.p.y);
  return segment_distance({x, y}, q.seg[s.seg].a, q.seg[s.seg].b);
}

// Is m (a point of an edge of the site's cell) inside the region (left of the outline)?
bool inside(const Site& s, const Quantised& q, const Point2& m) {
  if (!s.point) return cross(q.seg[s.seg].a, q.seg[s.seg].b, m) > 0;
  const std::size_t in = s.start ? q.prev[s.seg] : s.seg;   // the segment ending at the point
  const std::size_t out = s.start ? s.seg : q.next[s.seg];  // the segment leaving it
  const Point2 &u = q.seg[in].a, &p = s.p, &w = q.seg[out].b;
  const bool left_in = cross(u, p, m) > 0, left_out = cross(p, w, m) > 0;
  return cross(u, p, w) > 0 ? left_in && left_out : left_in || left_out;
}

// The edge from v0 to v1 as points with clearances, sampled per medial_axis.h.
MedialChain sample_edge(const Edge& e, const Site& a, const Site& b, const Quantised& q,
                        double tol) {
  const Point2 p0{e.vertex0()->x() / q.scale + q.cx, e.vertex0()->y() / q.scale + q.cy};
  const Point2 p1{e.vertex1()->x() / q.scale + q.cx, e.vertex1()->y() / q.scale + q.cy};
  MedialChain out{{p0.x, p0.y, clearance(a, q, p0.x, p0.y)}};
  const auto add = [&](double x, double y) { out.push_back({x, y, clearance(a, q, x, y)}); };
  if (!a.point && !b.point) {  // a bisector of two segments: clearance is linear along it
    add(p1.x, p1.y);
    return out;
  }
  const double c_min = std::min(out.front().clearance, clearance(a, q, p1.x, p1.y));
  if (e.is_linear()) {  // two points, or a point and a segment through it: sample the line
    const double half = a.point && b.point ? std::hypot(a.p.x - b.p.x, a.p.y - b.p.y) / 2 : c_min;
    const double step = std::max(std::sqrt(8 * tol * std::max(half, 1e-6)), tol);
    const int n = std::clamp(
        static_cast<int>(std::ceil(std::hypot(p1.x - p0.x, p1.y - p0.y) / step)), 1, 1000);
    for (int k = 1; k <= n; ++k) add(p0.x + (p1.x - p0.x) * k / n, p0.y + (p1.y - p0.y) * k / n);
    return out;
  }
  // A parabola: focus P (the point site), directrix the segment's line. In the frame
  // (A, u along the segment, nn its left normal) with P = (tp, hp): h(t) = ((t - tp)^2 + hp^2) / (2
  // hp).
  const Site& pt = a.point ? a : b;
  const Segment2& s = q.seg[(a.point ? b : a).seg];
  const double len = std::hypot(s.b.x - s.a.x, s.b.y - s.a.y);
  const double ux = (s.b.x - s.a.x) / len, uy = (s.b.y - s.a.y) / len, nx = -uy, ny = ux;
  const double tp = (pt.p.x - s.a.x) * ux + (pt.p.y - s.a.y) * uy;
  const double hp = (pt.p.x - s.a.x) * nx + (pt.p.y - s.a.y) * ny;
  const double t0 = (p0.x - s.a.x) * ux + (p0.y - s.a.y) * uy,
               t1 = (p1.x - s.a.x) * ux + (p1.y - s.a.y) * uy;
  const double step = std::max(std::sqrt(8 * tol * std::max(std::abs(hp) / 2, 1e-6)), tol);
  const int n = std::clamp(static_cast<int>(std::ceil(std::abs(t1 - t0) / step)), 1, 1000);
  for (int k = 1; k < n; ++k) {
    const double t = t0 + (t1 - t0) * k / n, h = ((t - tp) * (t - tp) + hp * hp) / (2 * hp);
    add(s.a.x + t * ux + h * nx, s.a.y + t * uy + h * ny);
  }
  add(p1.x, p1.y);
  return out;
}

// Joins edges (each a chain from its vertex0 to its vertex1) through vertices of degree two.
std::vector<MedialChain> join(std::vector<MedialChain> edges, const std::vector<const void*>& from,
                              const std::vector<const void*>& to) {
  std::unordered_map<const void*, std::vector<std::size_t>> at;
  for (std::size_t i = 0; i < edges.size(); ++i) at[from[i]].push_back(i), at[to[i]].push_back(i);
  std::vector<bool> used(edges.size(), false);
  std::vector<MedialChain> out;
  const auto extend = [&](MedialChain& chain, const void* v, std::size_t last) {
    while (at[v].size() == 2) {
      const std::size_t k = at[v][0] == last ? at[v][1] : at[v][0];
      if (used[k]) break;
      used[k] = true;
      const bool forward = from[k] == v;
      auto pts = edges[k];
      if (!forward) std::reverse(pts.begin(), pts.end());
      chain.insert(chain.end(), pts.begin() + 1, pts.end());
      v = forward ? to[k] : from[k];
      last = k;
    }
  };
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    MedialChain chain = edges[i];
    extend(chain, to[i], i);
    std::reverse(chain.begin(), chain.end());
    extend(chain, from[i], i);
    out.push_back(std::move(chain));
  }
  return out;
}

}  // namespace

Result<std::vector<MedialChain>> medial_axis(const std::vector<Segment2>& segments,
                                             double tolerance_mm) {
  auto q = quantise(segments);
  if (!q) return std::unexpected(q.error());
  Diagram vd;
  bp::construct_voronoi(q->input.begin(), q->input.end(), &vd);
  std::vector<MedialChain> edges;
  std::vector<const void*> from, to;
  for (const Edge& e : vd.edges()) {
    if (!e.is_primary() || !e.is_finite() || &e > e.twin()) continue;  // each pair once
    const Site a = site_of(*e.cell(), *q), b = site_of(*e.twin()->cell(), *q);
    MedialChain pts = sample_edge(e, a, b, *q, tolerance_mm);
    const MedialPoint& mid = pts[pts.size() / 2];
    const Point2 m = pts.size() > 2 ? Point2{mid.x, mid.y}
                                    : Point2{(pts.front().x + pts.back().x) / 2,
                                             (pts.front().y + pts.back().y) / 2};
    if (!inside(a, *q, m) || clearance(a, *q, m.x, m.y) <= 0) continue;
    edges.push_back(std::move(pts));
    from.push_back(e.vertex0());
    to.push_back(e.vertex1());
  }
  return join(std::move(edges), from, to);
}

}  // namespace basso::cam::detail
