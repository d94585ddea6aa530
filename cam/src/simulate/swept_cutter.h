#pragma once
// Private: the exact lowest point of a cutter swept along one straight segment (dry_run.h gives
// the method). SegmentSweep is set up once per segment; height(a, p) answers per grid sample
// from its position a along and p across the segment's XY projection.

#include <algorithm>
#include <cmath>
#include <limits>

#include "basso/cam/tool.h"
#include "basso/cam/toolpath.h"

namespace basso::cam::detail {

constexpr double kNoCut = std::numeric_limits<double>::infinity();

// The tool's profile with fast paths for the closed-form kinds.
struct CutterShape {
  const Tool* tool = nullptr;
  ToolKind kind = ToolKind::flat;
  double radius = 0, radius_sq = 0;
  double v_slope = 0;  // vbit: dh/dr = 1 / tan(theta / 2)
  double tip_r = 0;    // vbit: flat tip radius

  explicit CutterShape(const Tool& t);
  double h(double r) const {
    switch (kind) {
      case ToolKind::flat:
        return 0.0;
      case ToolKind::ball:
        return radius - std::sqrt(std::max(0.0, radius_sq - r * r));
      case ToolKind::vbit:
        return r <= tip_r ? 0.0 : (r - tip_r) * v_slope;
      default:
        return tool->profile(r);
    }
  }
};

struct SegmentSweep {
  const CutterShape* shape = nullptr;
  double x0 = 0, y0 = 0, z0 = 0;
  double ux = 1, uy = 0;   // XY direction (unit)
  double length = 0;       // XY length, mm
  double slope = 0;        // dz per mm of XY travel
  double z_low = 0;        // the lower end's Z
  double ball_factor = 0;  // ball: -slope / sqrt(1 + slope^2), the minimiser is ball_factor * rho
  bool vertical = false;   // no XY travel: a plunge or retract in place

  SegmentSweep(const CutterShape& s, const Point3& p0, const Point3& p1);

  // Along/across coordinates of (x, y).
  double along(double x, double y) const { return (x - x0) * ux + (y - y0) * uy; }
  double across(double x, double y) const { return (y - y0) * ux - (x - x0) * uy; }

  // Lowest cutter point over the segment at the sample with along = a, across = p;
  // kNoCut when the sample is outside the cutter's reach.
  double height(double a, double p) const { return height_below(a, p, kNoCut); }

  // As height(), but returns kNoCut early when the cutter cannot come below `current` there:
  // the lowest conceivable point is z_low + h(|p|) (lowest tip, closest approach).
  double height_below(double a, double p, double current) const {
    // Samples on the rim (distance R up to rounding) count as reached, consistently for every
    // segment, so that two moves meeting at a sample agree on it.
    constexpr double eps = 1e-9;
    const double p_sq = p * p;
    const double rho_sq = shape->radius_sq - p_sq;
    if (rho_sq < -eps) return kNoCut;
    if (vertical) {
      const double r_sq = a * a + p_sq;
      if (r_sq > shape->radius_sq + eps) return kNoCut;
      return z_low + shape->h(std::min(shape->radius, std::sqrt(r_sq)));
    }
    const double rho = std::sqrt(std::max(0.0, rho_sq));
    const double lo = std::max(-a, -rho);
    double hi = std::min(length - a, rho);
    if (lo > hi + eps) return kNoCut;
    hi = std::max(lo, hi);
    if (shape->kind == ToolKind::ball) {
      // h(|p|) = R - rho; the minimiser w* = -m rho / sqrt(1 + m^2).
      if (z_low + shape->radius - rho >= current) return kNoCut;
      const double w = std::clamp(ball_factor * rho, lo, hi);
      const double r_sq = w * w + p_sq;
      return z0 + slope * (a + w) + shape->radius -
             std::sqrt(std::max(0.0, shape->radius_sq - r_sq));
    }
    if (shape->kind == ToolKind::flat) {
      if (z_low >= current) return kNoCut;
      return z0 + slope * (a + (slope > 0 ? lo : hi));
    }
    return general(a, std::abs(p), rho, lo, hi, current);
  }

 private:
  double general(double a, double p, double rho, double lo, double hi, double current) const;
  double minimiser(double p, double rho, double lo, double hi) const;
};

}  // namespace basso::cam::detail
