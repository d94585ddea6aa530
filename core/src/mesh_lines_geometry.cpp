// Edge table, smoothing and feature edges of the mesh line drawings (mesh_lines_geometry.h).
#include "mesh_lines_geometry.h"

#include <algorithm>
#include <numbers>

#include "basso/core/mesh_features.h"

namespace basso::mesh_lines {

EdgeTable edge_table(const Mesh& mesh) {
  struct Half {
    std::uint32_t a, b, face;
  };
  std::vector<Half> halves;
  halves.reserve(mesh.triangles.size() * 3);
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t p = mesh.triangles[f][k], q = mesh.triangles[f][(k + 1) % 3];
      halves.push_back({std::min(p, q), std::max(p, q), f});
    }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.face < y.face;
  });
  EdgeTable t;
  for (const Half& h : halves) {
    if (t.edges.empty() || t.edges.back().a != h.a || t.edges.back().b != h.b)
      t.edges.push_back({h.a, h.b, {h.face, 0}, 0});
    Edge& e = t.edges.back();
    if (e.count < 2) e.faces[e.count] = h.face;
    ++e.count;
  }
  return t;
}

double median_edge_length(const Mesh& mesh, const EdgeTable& t) {
  std::vector<double> len;
  len.reserve(t.edges.size());
  for (const Edge& e : t.edges)
    len.push_back(length(sub(to_d(mesh.vertices[e.a]), to_d(mesh.vertices[e.b]))));
  if (len.empty()) return 0;
  auto mid = len.begin() + static_cast<std::ptrdiff_t>(len.size() / 2);
  std::nth_element(len.begin(), mid, len.end());
  return *mid;
}

std::vector<Vec3f> laplacian_smoothed(const Mesh& mesh, int passes) {
  std::vector<Vec3f> x = mesh.vertices;
  if (passes <= 0) return x;
  const EdgeTable t = edge_table(mesh);
  std::vector<Vec3d> sum(x.size());
  std::vector<int> n(x.size());
  for (int pass = 0; pass < passes; ++pass) {
    std::fill(sum.begin(), sum.end(), Vec3d{0, 0, 0});
    std::fill(n.begin(), n.end(), 0);
    for (const Edge& e : t.edges) {
      sum[e.a] = add(sum[e.a], to_d(x[e.b]));
      sum[e.b] = add(sum[e.b], to_d(x[e.a]));
      ++n[e.a], ++n[e.b];
    }
    for (std::size_t i = 0; i < x.size(); ++i)
      if (n[i] > 0)
        for (int k = 0; k < 3; ++k)
          x[i][k] = static_cast<float>(0.5 * (x[i][k] + sum[i][k] / n[i]));
  }
  return x;
}

std::vector<Vec3d> face_normals(const Mesh& mesh) {
  std::vector<Vec3d> n(mesh.triangles.size());
  for (std::size_t f = 0; f < n.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3d p0 = to_d(mesh.vertices[t[0]]);
    n[f] =
        normalized(cross(sub(to_d(mesh.vertices[t[1]]), p0), sub(to_d(mesh.vertices[t[2]]), p0)));
  }
  return n;
}

std::vector<Line3> feature_edges(const Mesh& mesh, const EdgeTable& t, const Vec3d& toward,
                                 const MeshLineOptions& o) {
  const std::vector<Vec3d> n = face_normals(mesh);
  const double cos_crease = std::cos(o.crease_angle_deg * std::numbers::pi / 180);
  std::vector<Line3> out;
  for (const Edge& e : t.edges) {
    const Vec3d a = to_d(mesh.vertices[e.a]), b = to_d(mesh.vertices[e.b]);
    if (e.count == 1) {
      if (o.contours) out.push_back({a, b, MeshLineKind::boundary});
      continue;
    }
    if (e.count != 2) continue;  // non-manifold: neither side is "the other face"
    const Vec3d& n0 = n[e.faces[0]];
    const Vec3d& n1 = n[e.faces[1]];
    if (o.contours && (dot(n0, toward) > 0) != (dot(n1, toward) > 0))
      out.push_back({a, b, MeshLineKind::contour});
    else if (o.creases && is_crease(n0, n1, cos_crease))
      out.push_back({a, b, MeshLineKind::crease});
  }
  return out;
}

}  // namespace basso::mesh_lines

namespace basso {

std::vector<std::array<std::uint32_t, 2>> crease_edges(const Mesh& mesh, double angle_deg) {
  using namespace mesh_lines;
  const EdgeTable t = edge_table(mesh);
  const std::vector<Vec3d> n = face_normals(mesh);
  const double cos_bound = std::cos(angle_deg * std::numbers::pi / 180);
  std::vector<std::array<std::uint32_t, 2>> out;
  for (const Edge& e : t.edges)
    if (e.count == 2 && is_crease(n[e.faces[0]], n[e.faces[1]], cos_bound))
      out.push_back({e.a, e.b});
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace basso
