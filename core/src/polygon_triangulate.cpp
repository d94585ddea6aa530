// Ear clipping of mesh-file polygons (OBJ, PLY and OFF faces with more than three corners).
// The polygon is projected onto the coordinate plane most nearly perpendicular to its Newell
// normal (Newell's method, see Sutherland, Sproull and Schumacker 1974), then ears are cut in
// order: a corner is an ear when it is convex and no other corner lies inside its triangle.
#include <array>
#include <cmath>

#include "mesh_readers.h"

namespace basso::mesh_detail {
namespace {

struct P2 {
  double x, y;
};

double cross(P2 a, P2 b, P2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

bool inside(P2 p, P2 a, P2 b, P2 c) {  // closed triangle a, b, c (counter-clockwise)
  return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}

}  // namespace

void triangulate_polygon(const std::vector<Vec3f>& vertices, std::span<const std::uint32_t> polygon,
                         std::vector<Triangle>& out) {
  const std::size_t n = polygon.size();
  if (n < 3) return;
  if (n == 3) {
    out.push_back({polygon[0], polygon[1], polygon[2]});
    return;
  }
  // Newell normal; drop its largest axis.
  std::array<double, 3> normal{0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f& a = vertices[polygon[i]];
    const Vec3f& b = vertices[polygon[(i + 1) % n]];
    normal[0] += (double(a[1]) - b[1]) * (double(a[2]) + b[2]);
    normal[1] += (double(a[2]) - b[2]) * (double(a[0]) + b[0]);
    normal[2] += (double(a[0]) - b[0]) * (double(a[1]) + b[1]);
  }
  int drop = 2;
  if (std::abs(normal[0]) >= std::abs(normal[1]) && std::abs(normal[0]) >= std::abs(normal[2]))
    drop = 0;
  else if (std::abs(normal[1]) >= std::abs(normal[2]))
    drop = 1;
  const int ax = (drop + 1) % 3, ay = (drop + 2) % 3;
  const bool flip = normal[drop] < 0;  // keep the 2-D polygon counter-clockwise
  std::vector<P2> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f& v = vertices[polygon[i]];
    p[i] = {double(v[ax]), flip ? -double(v[ay]) : double(v[ay])};
  }
  std::vector<std::size_t> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = i;
  std::size_t guard = 0;
  while (ring.size() > 3 && guard < 2 * n * n) {
    bool cut = false;
    for (std::size_t k = 0; k < ring.size() && !cut; ++k, ++guard) {
      const std::size_t m = ring.size();
      const std::size_t ia = ring[(k + m - 1) % m], ib = ring[k], ic = ring[(k + 1) % m];
      if (cross(p[ia], p[ib], p[ic]) <= 0) continue;  // reflex or flat corner
      bool ear = true;
      for (std::size_t j : ring)
        if (j != ia && j != ib && j != ic && inside(p[j], p[ia], p[ib], p[ic])) {
          ear = false;
          break;
        }
      if (!ear) continue;
      out.push_back({polygon[ia], polygon[ib], polygon[ic]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
      cut = true;
    }
    if (!cut) break;  // not a simple polygon: fan the rest
  }
  for (std::size_t k = 1; k + 1 < ring.size(); ++k)
    out.push_back({polygon[ring[0]], polygon[ring[k]], polygon[ring[k + 1]]});
}

}  // namespace basso::mesh_detail
