#pragma once
// Test helpers for toolpath properties, independent of the CL-map implementation: a brute-force
// drop-cutter straight from the tool profile, and a gouge check of every move at every grid line
// it crosses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "basso/cam/arc_geometry.h"
#include "basso/cam/cl/cl_map.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam::test {

// A tool of `kind` and diameter `d` (mm) named after its kind, with the shape parameters the
// other kinds ignore: bull corner radius 0.5 mm, V-bit 60° included, tapered ball tip 0.6 mm and
// 10° taper half-angle.
inline Tool make_tool(ToolKind kind, double d) {
  Tool t;
  t.name = std::string(to_string(kind));
  t.kind = kind;
  t.diameter_mm = d;
  t.corner_radius_mm = 0.5;
  t.included_angle_deg = 60;
  t.tip_diameter_mm = kind == ToolKind::tapered_ball ? 0.6 : 0.0;
  t.taper_half_angle_deg = 10;
  return t;
}

// A smooth random relief in [-depth, 0] with a little noise: bumps of random size and height.
inline Heightfield random_relief(int rows, int cols, double pitch, unsigned seed,
                                 double depth = 3.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Heightfield f(rows, cols, pitch, 0.0f);
  f.origin_x_mm = 10.0 * u(rng);
  f.origin_y_mm = -5.0 * u(rng);
  struct Bump {
    double x, y, s, a;
  };
  std::vector<Bump> bumps;
  for (int i = 0; i < 6; ++i)
    bumps.push_back({u(rng) * cols, u(rng) * rows, 3 + u(rng) * rows / 3.0, u(rng)});
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      double v = 0;
      for (const auto& b : bumps)
        v += b.a * std::exp(-((c - b.x) * (c - b.x) + (r - b.y) * (r - b.y)) / (2 * b.s * b.s));
      v = std::min(1.0, v) + 0.01 * u(rng);
      f.at(r, c) = static_cast<float>(-depth * (1.0 - std::min(1.0, v)));
    }
  return f;
}

// random_relief at 0.1 mm plus uniform noise of `noise` mm at every sample (a photograph's fur
// and edges), clamped to the stock top.
inline Heightfield uniform_noise_relief(int rows, int cols, unsigned seed, double noise) {
  Heightfield f = random_relief(rows, cols, 0.1, seed);
  std::mt19937 rng(seed + 100);
  std::uniform_real_distribution<double> u(0, 1);
  for (float& h : f.heights) h = static_cast<float>(std::min(0.0, h - noise * u(rng)));
  return f;
}

// Brute-force CL at an arbitrary XY point (double precision, from the profile).
inline double brute_cl(const Heightfield& f, const Tool& t, double x, double y, BorderMode border) {
  const double R = t.radius_mm(), p = f.pitch_mm;
  const double cx = (x - f.origin_x_mm) / p, cy = (y - f.origin_y_mm) / p;
  const int reach = static_cast<int>(std::ceil(R / p)) + 1;
  double best = -std::numeric_limits<double>::infinity();
  for (int r = static_cast<int>(std::floor(cy)) - reach;
       r <= static_cast<int>(std::ceil(cy)) + reach; ++r)
    for (int c = static_cast<int>(std::floor(cx)) - reach;
         c <= static_cast<int>(std::ceil(cx)) + reach; ++c) {
      const double d = std::hypot((c - cx) * p, (r - cy) * p);
      if (d > R + 1e-12) continue;
      const bool in = r >= 0 && c >= 0 && r < f.rows && c < f.cols;
      if (!in && border == BorderMode::open_air) continue;
      const double h = in ? f.at(r, c) : 0.0;
      best = std::max(best, h - t.profile(d));
    }
  return best;
}

// Brute-force CL map on the field's grid extended by `ring` samples on every side.
struct BruteMap {
  Heightfield cl;  // origin shifted by -ring samples
};
inline BruteMap brute_map(const Heightfield& f, const Tool& t, BorderMode border, int ring = 0) {
  BruteMap m;
  m.cl = Heightfield(f.rows + 2 * ring, f.cols + 2 * ring, f.pitch_mm);
  m.cl.origin_x_mm = f.origin_x_mm - ring * f.pitch_mm;
  m.cl.origin_y_mm = f.origin_y_mm - ring * f.pitch_mm;
  for (int r = 0; r < m.cl.rows; ++r)
    for (int c = 0; c < m.cl.cols; ++c)
      m.cl.at(r, c) =
          static_cast<float>(std::max(-1e30, brute_cl(f, t, m.cl.x_mm(c), m.cl.y_mm(r), border)));
  return m;
}

// Lowest (z - CL) over every grid line crossing of the segment a→b (CL linear along each grid line
// between its samples; at a sample it is the sample). Off the map counts as nothing to cut.
inline double min_clearance(const Heightfield& cl, const Point3& a, const Point3& b) {
  const double p = cl.pitch_mm;
  const double ax = (a.x - cl.origin_x_mm) / p, ay = (a.y - cl.origin_y_mm) / p;
  const double bx = (b.x - cl.origin_x_mm) / p, by = (b.y - cl.origin_y_mm) / p;
  auto at = [&](int r, int c) {
    return (r < 0 || c < 0 || r >= cl.rows || c >= cl.cols) ? -1e30
                                                            : static_cast<double>(cl.at(r, c));
  };
  double worst = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const double u0 = pass == 0 ? ax : ay, u1 = pass == 0 ? bx : by;
    const double v0 = pass == 0 ? ay : ax, v1 = pass == 0 ? by : bx;
    const int i0 = static_cast<int>(std::ceil(std::min(u0, u1) - 1e-9));
    const int i1 = static_cast<int>(std::floor(std::max(u0, u1) + 1e-9));
    for (int i = i0; i <= i1; ++i) {
      const double t = std::abs(u1 - u0) > 1e-12 ? std::clamp((i - u0) / (u1 - u0), 0.0, 1.0) : 0.0;
      const double v = v0 + t * (v1 - v0), z = a.z + t * (b.z - a.z);
      const int j = static_cast<int>(std::floor(v + 1e-9));
      const double fr = std::clamp(v - j, 0.0, 1.0);
      const double c0 = pass == 0 ? at(j, i) : at(i, j);
      const double c1 = fr > 1e-9 ? (pass == 0 ? at(j + 1, i) : at(i, j + 1)) : c0;
      worst = std::min(worst, z - (c0 + (c1 - c0) * fr));
      if (std::abs(u1 - u0) <= 1e-12) break;
    }
  }
  return worst;
}

inline bool is_arc(const Move& m) {
  return m.kind == MoveKind::arc_cw || m.kind == MoveKind::arc_ccw;
}

// The straight pieces a controller cuts for move m from `at`: the move itself, or for an arc both
// GRBL's own chords (mc_arc at arc_tolerance 0.002 mm, its default) and fine chords (0.1 um) of
// the ideal arc that LinuxCNC cuts.
inline std::vector<std::pair<Point3, Point3>> move_pieces(const Point3& at, const Move& m) {
  if (!is_arc(m)) return {{at, m.end}};
  std::vector<std::pair<Point3, Point3>> out;
  const std::size_t n = std::max<std::size_t>(1, grbl_arc_segments(at, m, 0.002));
  Point3 p = at;
  for (std::size_t k = 1; k <= n; ++k) {
    const Point3 q = k == n ? m.end : arc_point(at, m, double(k) / double(n));
    out.push_back({p, q});
    p = q;
  }
  p = at;
  for (const Point3& q : arc_chords(at, m, 1e-4)) out.push_back({p, q}), p = q;
  return out;
}

// Lowest (z - CL) of the segment a→b at the grid samples it passes over (within 1e-6 samples):
// where the CL is known exactly. Used for arc chords, whose ends lie between samples, where the
// CL is not the linear interpolation min_clearance assumes (the exact test of arcs is the swept
// check, tests/cam/raster_arcs_test.cpp).
inline double min_clearance_at_samples(const Heightfield& cl, const Point3& a, const Point3& b) {
  const double p = cl.pitch_mm;
  const double ax = (a.x - cl.origin_x_mm) / p, ay = (a.y - cl.origin_y_mm) / p;
  const double bx = (b.x - cl.origin_x_mm) / p, by = (b.y - cl.origin_y_mm) / p;
  const bool along_x = std::abs(bx - ax) >= std::abs(by - ay);
  const double u0 = along_x ? ax : ay, u1 = along_x ? bx : by, v0 = along_x ? ay : ax,
               v1 = along_x ? by : bx;
  double worst = std::numeric_limits<double>::infinity();
  if (std::abs(u1 - u0) < 1e-12) return worst;
  for (int i = static_cast<int>(std::ceil(std::min(u0, u1) - 1e-6));
       i <= static_cast<int>(std::floor(std::max(u0, u1) + 1e-6)); ++i) {
    const double t = std::clamp((i - u0) / (u1 - u0), 0.0, 1.0), v = v0 + t * (v1 - v0);
    const int j = static_cast<int>(std::lround(v));
    if (std::abs(v - j) > 1e-6) continue;
    const int r = along_x ? j : i, c = along_x ? i : j;
    if (r < 0 || c < 0 || r >= cl.rows || c >= cl.cols) continue;
    worst = std::min(worst, a.z + t * (b.z - a.z) - cl.at(r, c));
  }
  return worst;
}

// Every move (rapids included; arcs as move_pieces, at the samples they pass) of the operation,
// from its first end point on, is at or above the CL minus `slack` at every grid line it crosses;
// returns the lowest clearance found.
inline double lowest_clearance(const Heightfield& cl, const Operation& op) {
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < op.moves.size(); ++i) {
    if (!is_arc(op.moves[i])) {
      worst = std::min(worst, min_clearance(cl, op.moves[i - 1].end, op.moves[i].end));
      continue;
    }
    for (const auto& [a, b] : move_pieces(op.moves[i - 1].end, op.moves[i]))
      worst = std::min(worst, min_clearance_at_samples(cl, a, b));
  }
  return worst;
}

}  // namespace basso::cam::test
