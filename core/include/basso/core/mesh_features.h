#pragma once
// Differential features of a triangle mesh behind the line drawings (mesh_lines.h), public so that
// tests can hold them against CGAL (tests/core/mesh_features_cgal_test.cpp: jet fitting and
// Polygon_mesh_processing::detect_sharp_edges) without CGAL in the product:
//  - per-vertex principal curvatures by Rusinkiewicz 2004 ("Estimating curvatures and their
//    derivatives on triangle meshes", §3–4), the estimator of the suggestive contours;
//  - creases: the edges whose two face normals make an angle above a bound, the test of
//    detect_sharp_edges and of the drawing's creases.
#include <array>
#include <cstdint>
#include <vector>

#include "basso/core/mesh.h"
#include "basso/core/zbuffer.h"

namespace basso {

struct VertexCurvature {
  Vec3d normal{0, 0, 0};  // unit vertex normal (Max 1999 weights); zero for an isolated vertex
  // Principal curvatures, k1 >= k2, 1/model units, in the sign convention II = dn (Rusinkiewicz):
  // positive where the surface bends away from the normal (a sphere with outward normals: +1/R).
  double k1 = 0, k2 = 0;
  Vec3d d1{0, 0, 0}, d2{0, 0, 0};  // unit principal directions, tangent, d1 × d2 = normal
};

// Per vertex of `mesh` (indices valid, as clean_mesh promises).
std::vector<VertexCurvature> vertex_curvatures(const Mesh& mesh);

// The creases at `angle_deg` ((0, 180)): the edges {a, b} (a < b) with exactly two triangles whose
// unit normals n0, n1 have n0·n1 < cos(angle_deg), sorted. Boundary and non-manifold edges are
// never creases (the drawing shows boundaries as their own kind). A degenerate triangle has a zero
// normal: its edges are creases for angles under 90°, as in CGAL.
std::vector<std::array<std::uint32_t, 2>> crease_edges(const Mesh& mesh, double angle_deg);

}  // namespace basso
