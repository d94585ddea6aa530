#pragma once
// Private to the mesh line drawings (mesh_lines.h): small vector algebra in double, the mesh's edge
// table, feature edges (contours, boundaries, creases) and suggestive contours as 3D segments.
#include <cmath>
#include <cstdint>
#include <vector>

#include "basso/core/mesh.h"
#include "basso/core/mesh_lines.h"
#include "basso/core/zbuffer.h"

namespace basso::mesh_lines {

inline Vec3d to_d(const Vec3f& p) { return {p[0], p[1], p[2]}; }
inline Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3d add(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3d scale(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double dot(const Vec3d& a, const Vec3d& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double length(const Vec3d& a) { return std::sqrt(dot(a, a)); }
inline Vec3d normalized(const Vec3d& a) {
  const double n = length(a);
  return n > 0 ? scale(a, 1 / n) : Vec3d{0, 0, 0};
}

// A line of the drawing in model space.
struct Line3 {
  Vec3d a, b;
  MeshLineKind kind = MeshLineKind::contour;
};

// One undirected edge and the triangles that use it (faces[0..count), at most 2 kept; count may be
// larger for non-manifold edges).
struct Edge {
  std::uint32_t a = 0, b = 0;  // a < b
  std::uint32_t faces[2] = {0, 0};
  std::uint32_t count = 0;
};
struct EdgeTable {
  std::vector<Edge> edges;
};
EdgeTable edge_table(const Mesh& mesh);

// Median edge length ē (model units), the mesh's feature size.
double median_edge_length(const Mesh& mesh, const EdgeTable& edges);

// Uniform Laplacian smoothing: `passes` × (x ← (x + mean of the edge neighbours) / 2).
std::vector<Vec3f> laplacian_smoothed(const Mesh& mesh, int passes);

// Face normals (unit; zero for degenerate faces).
std::vector<Vec3d> face_normals(const Mesh& mesh);

// The crease test of crease_edges (mesh_features.h) and the drawing: unit normals more than the
// bound apart.
inline bool is_crease(const Vec3d& n0, const Vec3d& n1, double cos_bound) {
  return dot(n0, n1) < cos_bound;
}

// Occluding contours, boundaries and creases, as the options ask.
std::vector<Line3> feature_edges(const Mesh& mesh, const EdgeTable& edges, const Vec3d& toward,
                                 const MeshLineOptions& options);

// Suggestive contours (DeCarlo et al. 2003) on front faces, kept where D_w κ_r > threshold (model
// units⁻²); curvatures by Rusinkiewicz 2004 (mesh_lines_curvature.cpp).
std::vector<Line3> suggestive_contours(const Mesh& mesh, const EdgeTable& edges,
                                       const Vec3d& toward, double threshold);

}  // namespace basso::mesh_lines
