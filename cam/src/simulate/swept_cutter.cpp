#include "simulate/swept_cutter.h"

#include <algorithm>
#include <numbers>

#include "basso/cam/simulate/dry_run.h"

namespace basso::cam::detail {

CutterShape::CutterShape(const Tool& t) : tool(&t), kind(t.kind), radius(t.radius_mm()) {
  radius_sq = radius * radius;
  if (kind == ToolKind::vbit) {
    v_slope = 1.0 / std::tan(t.included_angle_deg * std::numbers::pi / 360.0);
    tip_r = t.tip_diameter_mm / 2.0;
  }
}

SegmentSweep::SegmentSweep(const CutterShape& s, const Point3& p0, const Point3& p1)
    : shape(&s), x0(p0.x), y0(p0.y), z0(p0.z) {
  const double dx = p1.x - p0.x, dy = p1.y - p0.y;
  // Axis-aligned moves (raster passes, links) skip hypot: exactly |dx| or |dy| either way.
  length = dy == 0.0 ? std::abs(dx) : dx == 0.0 ? std::abs(dy) : std::hypot(dx, dy);
  if (length < 1e-9) {
    vertical = true;
    length = 0.0;
    z_low = std::min(p0.z, p1.z);
    return;
  }
  z_low = std::min(p0.z, p1.z);
  ux = dx / length;
  uy = dy / length;
  slope = (p1.z - p0.z) / length;
  ball_factor = -slope / std::sqrt(1.0 + slope * slope);
}

// Unconstrained minimiser w* of g(w) = slope * w + h(sqrt(w^2 + p^2)) (the caller clamps it to
// [lo, hi]; g is convex, so the clamped minimiser is the constrained one).
double SegmentSweep::minimiser(double p, double rho, double lo, double hi) const {
  const double m = slope;
  if (m == 0.0) return 0.0;  // symmetric profile: the closest point
  switch (shape->kind) {
    case ToolKind::flat:
      return m > 0 ? lo : hi;
    case ToolKind::ball:
      // d/dw [m w - sqrt(rho^2 - w^2)] = 0  ->  w = -m rho / sqrt(1 + m^2)
      return -m * rho / std::sqrt(1.0 + m * m);
    case ToolKind::vbit: {
      const double k = shape->v_slope, c = std::abs(m) / k;
      const double direction = m > 0 ? -1.0 : 1.0;
      if (c >= 1.0) return direction * 1e300;         // the cone is shallower than the move
      const double r_c = p / std::sqrt(1.0 - c * c);  // where |w| / r = c on the cone
      if (r_c >= shape->tip_r) return direction * c * r_c;
      return direction * std::sqrt(std::max(0.0, shape->tip_r * shape->tip_r - p * p));
    }
    default: {
      // Golden-section search on the convex g over [lo, hi].
      auto g = [&](double w) { return m * w + shape->h(std::sqrt(w * w + p * p)); };
      constexpr double inv_phi = 0.6180339887498949;
      double a = lo, b = hi;
      double c1 = b - inv_phi * (b - a), c2 = a + inv_phi * (b - a);
      double g1 = g(c1), g2 = g(c2);
      while (b - a > 1e-9) {
        if (g1 <= g2) {
          b = c2;
          c2 = c1;
          g2 = g1;
          c1 = b - inv_phi * (b - a);
          g1 = g(c1);
        } else {
          a = c1;
          c1 = c2;
          g1 = g2;
          c2 = a + inv_phi * (b - a);
          g2 = g(c2);
        }
      }
      const double mid = 0.5 * (a + b);
      // Endpoints too: the search brackets the minimum, but a flat g may sit at an end.
      double best = mid, best_g = g(mid);
      if (g(lo) < best_g) best = lo, best_g = g(lo);
      if (g(hi) < best_g) best = hi;
      return best;
    }
  }
}

double SegmentSweep::general(double a, double p, double rho, double lo, double hi,
                             double current) const {
  if (z_low + shape->h(p) >= current) return kNoCut;
  const double w = std::clamp(minimiser(p, rho, lo, hi), lo, hi);
  return z0 + slope * (a + w) + shape->h(std::min(shape->radius, std::sqrt(w * w + p * p)));
}

}  // namespace basso::cam::detail

namespace basso::cam {

double swept_cutter_height(const Tool& tool, const Point3& p0, const Point3& p1, double qx,
                           double qy) {
  const detail::CutterShape shape(tool);
  const detail::SegmentSweep sweep(shape, p0, p1);
  return sweep.height(sweep.along(qx, qy), sweep.across(qx, qy));
}

}  // namespace basso::cam
