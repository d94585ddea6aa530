#include "cl/cl_grid_check.h"

#include <algorithm>
#include <cmath>

namespace basso::cam::detail {
namespace {

// z of the segment at parameter u.
double lerp(double a, double b, double u) { return a + (b - a) * u; }

}  // namespace

bool segment_clear_of_cl(const Heightfield& cl, const Point3& a, const Point3& b, double eps) {
  const double p = cl.pitch_mm;
  const double ax = (a.x - cl.origin_x_mm) / p, ay = (a.y - cl.origin_y_mm) / p;
  const double bx = (b.x - cl.origin_x_mm) / p, by = (b.y - cl.origin_y_mm) / p;
  auto value = [&](int r, int c) -> double {
    if (r < 0 || c < 0 || r >= cl.rows || c >= cl.cols) return -1e300;  // off the map: nothing
    return cl.at(r, c);
  };
  // Crossings of vertical grid lines x = c (interpolate along y between rows).
  for (int pass = 0; pass < 2; ++pass) {
    const double u0 = pass == 0 ? ax : ay, u1 = pass == 0 ? bx : by;  // coordinate across lines
    const double v0 = pass == 0 ? ay : ax, v1 = pass == 0 ? by : bx;  // coordinate along a line
    const int i0 = static_cast<int>(std::ceil(std::min(u0, u1) - 1e-9));
    const int i1 = static_cast<int>(std::floor(std::max(u0, u1) + 1e-9));
    for (int i = i0; i <= i1; ++i) {
      double t = std::abs(u1 - u0) > 1e-12 ? (i - u0) / (u1 - u0) : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      const double v = lerp(v0, v1, t);
      const double z = lerp(a.z, b.z, t);
      const int j = static_cast<int>(std::floor(v + 1e-9));
      const double f = std::clamp(v - j, 0.0, 1.0);
      const double at_j = pass == 0 ? value(j, i) : value(i, j);
      const double at_j1 = f > 1e-9 ? (pass == 0 ? value(j + 1, i) : value(i, j + 1)) : at_j;
      const double clv = at_j + (at_j1 - at_j) * f;
      if (z < clv - eps) return false;
      if (std::abs(u1 - u0) <= 1e-12) break;  // segment along the line: sampled by the other pass
    }
  }
  return true;
}

bool segment_clear_conservative(const Heightfield& cl, const Point3& a, const Point3& b) {
  const double p = cl.pitch_mm;
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25 * p))));
  for (int s = 0; s <= steps; ++s) {
    const double u = static_cast<double>(s) / steps;
    const double x = (lerp(a.x, b.x, u) - cl.origin_x_mm) / p;
    const double y = (lerp(a.y, b.y, u) - cl.origin_y_mm) / p;
    const double z = lerp(a.z, b.z, u);
    const int c = static_cast<int>(std::floor(x)), r = static_cast<int>(std::floor(y));
    for (int dr = 0; dr <= 1; ++dr)
      for (int dc = 0; dc <= 1; ++dc) {
        const int rr = r + dr, cc = c + dc;
        if (rr < 0 || cc < 0 || rr >= cl.rows || cc >= cl.cols) continue;
        if (z < cl.at(rr, cc) - 1e-9) return false;
      }
  }
  return true;
}

}  // namespace basso::cam::detail
