#include "basso/cam/arc_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace basso::cam {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kAngularEpsilon = 5e-7;  // GRBL ARC_ANGULAR_TRAVEL_EPSILON

struct ArcFrame {
  PlaneAxes axes;
  double cu, cv;  // centre
  double r0, r1;  // start and end radius
  double a0;      // start angle
  double sweep;   // signed
  double z0, z1;  // linear axis at start and end
};

ArcFrame frame(const Point3& start, const Move& move) {
  ArcFrame f;
  f.axes = plane_axes(move.plane);
  f.cu = coordinate(move.center, f.axes.u);
  f.cv = coordinate(move.center, f.axes.v);
  const double su = coordinate(start, f.axes.u) - f.cu, sv = coordinate(start, f.axes.v) - f.cv;
  const double eu = coordinate(move.end, f.axes.u) - f.cu,
               ev = coordinate(move.end, f.axes.v) - f.cv;
  f.r0 = std::hypot(su, sv);
  f.r1 = std::hypot(eu, ev);
  f.a0 = std::atan2(sv, su);
  f.sweep = sweep_angle(start, move);
  f.z0 = coordinate(start, f.axes.linear);
  f.z1 = coordinate(move.end, f.axes.linear);
  return f;
}

}  // namespace

PlaneAxes plane_axes(Plane plane) {
  switch (plane) {
    case Plane::xy:
      return {0, 1, 2};
    case Plane::xz:
      return {2, 0, 1};
    case Plane::yz:
      return {1, 2, 0};
  }
  return {};
}

double coordinate(const Point3& p, int axis) { return axis == 0 ? p.x : axis == 1 ? p.y : p.z; }

void set_coordinate(Point3& p, int axis, double value) {
  (axis == 0 ? p.x : axis == 1 ? p.y : p.z) = value;
}

double sweep_angle(const Point3& start, const Move& move) {
  const PlaneAxes a = plane_axes(move.plane);
  const double cu = coordinate(move.center, a.u), cv = coordinate(move.center, a.v);
  const double su = coordinate(start, a.u) - cu, sv = coordinate(start, a.v) - cv;
  const double eu = coordinate(move.end, a.u) - cu, ev = coordinate(move.end, a.v) - cv;
  // GRBL mc_arc: angle between the radius vectors, then wrapped into the arc's direction.
  double angle = std::atan2(su * ev - sv * eu, su * eu + sv * ev);
  const bool clockwise = move.kind == MoveKind::arc_cw;
  if (clockwise) {
    if (angle >= -kAngularEpsilon) angle -= kTwoPi;
  } else {
    if (angle <= kAngularEpsilon) angle += kTwoPi;
  }
  const int extra = std::max(0, move.turns - 1);
  return angle + (clockwise ? -1.0 : 1.0) * kTwoPi * extra;
}

double arc_length(const Point3& start, const Move& move) {
  const ArcFrame f = frame(start, move);
  const double planar = std::abs(f.sweep) * 0.5 * (f.r0 + f.r1);
  return std::hypot(planar, f.z1 - f.z0);
}

Point3 arc_point(const Point3& start, const Move& move, double s) {
  if (s >= 1.0) return move.end;
  const ArcFrame f = frame(start, move);
  const double angle = f.a0 + s * f.sweep;
  const double r = f.r0 + s * (f.r1 - f.r0);
  Point3 p = start;
  set_coordinate(p, f.axes.u, f.cu + r * std::cos(angle));
  set_coordinate(p, f.axes.v, f.cv + r * std::sin(angle));
  set_coordinate(p, f.axes.linear, f.z0 + s * (f.z1 - f.z0));
  return p;
}

std::vector<Point3> arc_chords(const Point3& start, const Move& move, double tol) {
  const ArcFrame f = frame(start, move);
  const double r = std::max(f.r0, f.r1);
  std::size_t n = 1;
  if (r > tol && tol > 0) {
    // A chord over angle phi deviates r (1 - cos(phi/2)) from the arc.
    const double phi = 2.0 * std::acos(std::clamp(1.0 - tol / r, -1.0, 1.0));
    n = static_cast<std::size_t>(std::ceil(std::abs(f.sweep) / std::max(phi, 1e-9)));
  } else {
    n = static_cast<std::size_t>(std::ceil(std::abs(f.sweep) / (std::numbers::pi / 2)));
  }
  n = std::clamp<std::size_t>(n, 1, 1'000'000);
  std::vector<Point3> points;
  points.reserve(n);
  for (std::size_t i = 1; i <= n; ++i)
    points.push_back(arc_point(start, move, double(i) / double(n)));
  return points;
}

std::size_t grbl_arc_segments(const Point3& start, const Move& move, double tol) {
  const ArcFrame f = frame(start, move);
  const double r = f.r0;
  const double denom = std::sqrt(std::max(0.0, tol * (2.0 * r - tol)));
  if (denom <= 0) return 0;
  return static_cast<std::size_t>(std::floor(std::abs(0.5 * f.sweep * r) / denom));
}

}  // namespace basso::cam
