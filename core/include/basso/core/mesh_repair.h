#pragma once
// Optional mesh repair before the relief (`--repair`), with CGAL's Polygon Mesh Processing behind
// basso's own types (the only CGAL translation unit is core/src/mesh_repair_cgal.cpp):
//  1. repair_polygon_soup: merge duplicate points, drop degenerate and duplicate polygons;
//  2. orient_polygon_soup: consistent orientation (vertices on non-manifold edges are duplicated
//     so that the result is a valid polygon mesh);
//  3. stitch_borders: merge border edges that coincide;
//  4. triangulate_hole on every boundary cycle of at most max_hole_edges edges;
//  5. self_intersections: count intersecting triangle pairs (reported, not changed).
// The relief itself does not need any of it (it takes open, non-manifold meshes); repair helps
// where a model's holes would show as background through the relief.

#include <cstdint>

#include "basso/base/cancel.h"
#include "basso/base/error.h"
#include "basso/core/mesh.h"

namespace basso {

struct MeshRepairOptions {
  bool fill_holes = true;  // triangulate boundary cycles (default on)
  // Largest hole filled, in boundary edges (triangulate_hole is cubic in it). Default 500,
  // range [3, 100000].
  std::uint64_t max_hole_edges = 500;
  bool find_self_intersections = true;  // count intersecting triangle pairs (default on)
};

struct MeshRepairReport {
  bool oriented = false;                // orient_polygon_soup made the orientation consistent
                                        // without duplicating points
  std::uint64_t duplicated_points = 0;  // points orient_polygon_soup duplicated (non-manifold)
  std::uint64_t stitched = 0;           // border halfedge pairs stitched
  std::uint64_t holes_filled = 0;
  std::uint64_t holes_left = 0;          // boundary cycles over max_hole_edges
  std::uint64_t self_intersections = 0;  // intersecting triangle pairs (after repair)
  std::uint64_t triangles = 0;           // of the result
};

// The repaired mesh. Errors: invalid_argument for options; bad_format "no triangles" when
// nothing is left; internal when CGAL throws (the message says which step).
Result<Mesh> repair_mesh(const Mesh& mesh, const MeshRepairOptions& options = {},
                         MeshRepairReport* report = nullptr);

}  // namespace basso
