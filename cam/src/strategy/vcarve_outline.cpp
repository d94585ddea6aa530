// Outlines for V-carving (vcarve.h): from a mask, from polylines, and their validation.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "basso/cam/strategy/vcarve.h"
#include "basso/cam/strategy/waterline.h"
#include "vcarve_geometry.h"

namespace basso::cam {
namespace {

std::unexpected<Error> bad(std::string message) {
  return fail(ErrorCode::invalid_argument, std::move(message));
}

std::string where(std::size_t loop, std::size_t point) {
  return "outline loop " + std::to_string(loop) + " point " + std::to_string(point);
}

// Drops repeated points and points on the straight line between their neighbours.
std::vector<Point2> without_collinear(std::vector<Point2> pts) {
  bool changed = true;
  while (changed && pts.size() >= 3) {
    changed = false;
    std::vector<Point2> out;
    out.reserve(pts.size());
    const std::size_t n = pts.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point2& a = out.empty() ? pts[(i + n - 1) % n] : out.back();
      const Point2& b = pts[i];
      const Point2& c = pts[(i + 1) % n];
      const double len = std::hypot(c.x - a.x, c.y - a.y);
      if (b == a || std::abs(detail::cross(a, b, c)) <= 1e-12 * std::max(len * len, 1e-12)) {
        changed = true;
        continue;
      }
      out.push_back(b);
    }
    pts = std::move(out);
  }
  return pts;
}

bool proper_or_touching(const detail::Segment2& s, const detail::Segment2& t) {
  const double d1 = detail::cross(s.a, s.b, t.a), d2 = detail::cross(s.a, s.b, t.b);
  const double d3 = detail::cross(t.a, t.b, s.a), d4 = detail::cross(t.a, t.b, s.b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  const auto on = [](const Point2& p, const detail::Segment2& g, double d) {
    return d == 0 && std::min(g.a.x, g.b.x) <= p.x && p.x <= std::max(g.a.x, g.b.x) &&
           std::min(g.a.y, g.b.y) <= p.y && p.y <= std::max(g.a.y, g.b.y);
  };
  return on(t.a, s, d1) || on(t.b, s, d2) || on(s.a, t, d3) || on(s.b, t, d4);
}

}  // namespace

Result<Outline> outline_of_mask(const Heightfield& field) {
  if (!field.has_mask() || field.mask.size() != field.size())
    return bad(
        "V-carving a relief needs its mask (a picture with transparency): the outline is the "
        "mask's edge");
  Heightfield m(field.rows, field.cols, field.pitch_mm, 0.0f);
  m.origin_x_mm = field.origin_x_mm, m.origin_y_mm = field.origin_y_mm;
  bool any = false;
  for (std::size_t i = 0; i < m.size(); ++i)
    m.heights[i] = field.mask[i] ? 1.0f : 0.0f, any |= field.mask[i] != 0;
  if (!any) return bad("the mask has no part sample: nothing to V-carve");
  Outline out;
  for (auto& loop : iso_contours(m, 0.5, 0.0)) {
    std::vector<Point2> pts;
    for (std::size_t i = 0; i + 1 < loop.size(); ++i) pts.push_back({loop[i].x, loop[i].y});
    pts = without_collinear(std::move(pts));
    if (pts.size() >= 3) out.loops.push_back(std::move(pts));
  }
  return out;
}

Result<Outline> outline_from_polylines(const std::vector<std::vector<Point2>>& polylines,
                                       double join_mm) {
  Outline out;
  for (std::size_t i = 0; i < polylines.size(); ++i) {
    const auto& p = polylines[i];
    if (p.size() < 2) continue;
    const double gap = std::hypot(p.front().x - p.back().x, p.front().y - p.back().y);
    if (gap > join_mm) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.4g mm", gap);
      return bad("polyline " + std::to_string(i) + " is open (its ends are " + buf +
                 " apart): V-carving needs closed outlines");
    }
    std::vector<Point2> pts(p.begin(), p.end() - 1);
    pts = without_collinear(std::move(pts));
    if (pts.size() >= 3) out.loops.push_back(std::move(pts));
  }
  return out;
}

Result<void> check_outline(const Outline& outline) {
  if (outline.loops.empty()) return bad("the outline is empty: nothing to V-carve");
  std::vector<detail::Segment2> segs;
  for (std::size_t l = 0; l < outline.loops.size(); ++l) {
    const auto& loop = outline.loops[l];
    if (loop.size() < 3) return bad(where(l, 0) + ": a loop needs at least 3 points");
    for (std::size_t i = 0; i < loop.size(); ++i) {
      if (!std::isfinite(loop[i].x) || !std::isfinite(loop[i].y))
        return bad(where(l, i) + " is not finite");
      const Point2& b = loop[(i + 1) % loop.size()];
      if (loop[i] == b) return bad(where(l, i) + " repeats the next point");
      segs.push_back({loop[i], b, static_cast<int>(l), static_cast<int>(i)});
    }
    if (std::abs(detail::signed_area(loop)) < 1e-12)
      return bad("outline loop " + std::to_string(l) + " has no area");
  }
  // Sweep over x: only segments whose x ranges overlap are compared.
  std::vector<std::size_t> order(segs.size());
  std::iota(order.begin(), order.end(), 0);
  const auto lo = [&](std::size_t k) { return std::min(segs[k].a.x, segs[k].b.x); };
  const auto hi = [&](std::size_t k) { return std::max(segs[k].a.x, segs[k].b.x); };
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return lo(a) < lo(b); });
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto& s = segs[order[i]];
    for (std::size_t j = i + 1; j < order.size() && lo(order[j]) <= hi(order[i]); ++j) {
      const auto& t = segs[order[j]];
      if (std::max(std::min(s.a.y, s.b.y), std::min(t.a.y, t.b.y)) >
          std::min(std::max(s.a.y, s.b.y), std::max(t.a.y, t.b.y)))
        continue;
      const int n = static_cast<int>(outline.loops[static_cast<std::size_t>(s.loop)].size());
      const bool neighbours =
          s.loop == t.loop && ((s.index + 1) % n == t.index || (t.index + 1) % n == s.index);
      if (neighbours) {
        // Adjacent segments share one end; they must not fold back onto each other.
        const bool s_first = s.b == t.a;
        const Point2& shared = s_first ? s.b : s.a;
        const Point2& p = s_first ? s.a : s.b;
        const Point2& q = s_first ? t.b : t.a;
        if (detail::cross(p, shared, q) == 0 &&
            (p.x - shared.x) * (q.x - shared.x) + (p.y - shared.y) * (q.y - shared.y) > 0)
          return bad(where(static_cast<std::size_t>(s.loop), static_cast<std::size_t>(s.index)) +
                     ": the outline folds back on itself");
        continue;
      }
      if (proper_or_touching(s, t))
        return bad(where(static_cast<std::size_t>(s.loop), static_cast<std::size_t>(s.index)) +
                   " crosses or touches " +
                   where(static_cast<std::size_t>(t.loop), static_cast<std::size_t>(t.index)) +
                   ": outlines must not cross themselves or each other");
    }
  }
  return {};
}

}  // namespace basso::cam
