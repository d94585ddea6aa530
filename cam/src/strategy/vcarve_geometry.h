#pragma once
// Private: small plane geometry for V-carving (outlines, distances, inside tests).

#include <algorithm>
#include <cmath>
#include <vector>

#include "basso/cam/strategy/vcarve.h"

namespace basso::cam::detail {

struct Segment2 {
  Point2 a, b;
  int loop = 0, index = 0;  // where it came from in the outline
};

// Twice the signed area of triangle abc (> 0 when counter-clockwise).
inline double cross(const Point2& a, const Point2& b, const Point2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

inline double signed_area(const std::vector<Point2>& loop) {
  double s = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Point2& p = loop[i];
    const Point2& q = loop[(i + 1) % loop.size()];
    s += p.x * q.y - q.x * p.y;
  }
  return s / 2;
}

// Euclidean distance from p to the segment ab.
inline double segment_distance(const Point2& p, const Point2& a, const Point2& b) {
  const double ux = b.x - a.x, uy = b.y - a.y, l2 = ux * ux + uy * uy;
  const double t = l2 > 0 ? std::clamp(((p.x - a.x) * ux + (p.y - a.y) * uy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - a.x - t * ux, p.y - a.y - t * uy);
}

// The outline's segments, each loop oriented so that the inside (even-odd rule) is on its left:
// outer loops counter-clockwise, holes clockwise.
std::vector<Segment2> oriented_segments(const Outline& outline);

// Even-odd inside test.
bool inside_outline(const Outline& outline, const Point2& p);

}  // namespace basso::cam::detail
