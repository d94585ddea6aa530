#pragma once
// Cleaning a loaded mesh for the relief: weld vertices (exact, then within a tolerance relative to
// the bounding-box diagonal), drop zero-area triangles and unused vertices, and count what the
// topology looks like (boundary loops, non-manifold edges). Nothing here needs, or makes, a
// watertight mesh.

#include <cstdint>
#include <string>

#include "basso/base/error.h"
#include "basso/core/mesh.h"

namespace basso {

struct MeshCleanOptions {
  // After exact welding, vertices within weld_tolerance × (bounding-box diagonal) of an earlier
  // kept vertex are merged into it (greedy, in file order). 0 = exact welding only. Unitless,
  // default 1e-6, range [0, 1e-2].
  double weld_tolerance = 1e-6;
  // Triangles whose area is at most area_tolerance × diagonal² (after welding) are dropped as
  // zero-area. Unitless, default 1e-14, range [0, 1e-3].
  double area_tolerance = 1e-14;
};

// What the file held and what cleaning made of it (mesh-info and report.json print it).
struct MeshReport {
  std::uint64_t input_vertices = 0;
  std::uint64_t input_triangles = 0;     // after triangulating polygons
  std::uint64_t welded_vertices = 0;     // input vertices merged into another one
  std::uint64_t unused_vertices = 0;     // vertices no kept triangle uses (dropped)
  std::uint64_t dropped_triangles = 0;   // zero-area triangles (repeated corner or collinear)
  std::uint64_t vertices = 0;            // kept
  std::uint64_t triangles = 0;           // kept
  std::uint64_t edges = 0;               // distinct undirected edges
  std::uint64_t boundary_edges = 0;      // used by one triangle
  std::uint64_t boundary_loops = 0;      // connected chains of boundary edges
  std::uint64_t non_manifold_edges = 0;  // used by three or more triangles
  double diagonal = 0;                   // bounding-box diagonal, model units
  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
};

struct CleanMesh {
  Mesh mesh;
  MeshReport report;
};

// Errors (naming `name`): invalid_argument for options out of range (field named); bad_format
// "no triangles" for an empty mesh and "every triangle has zero area" when cleaning leaves none.
Result<CleanMesh> clean_mesh(const Mesh& mesh, const std::string& name,
                             const MeshCleanOptions& options = {});

// Fills the edge counts of `report` (edges, boundary_edges, boundary_loops, non_manifold_edges).
// Every vertex index must be < mesh.vertices.size() (as clean_mesh leaves them).
void count_topology(const Mesh& mesh, MeshReport& report);

}  // namespace basso

namespace basso {
// The report as "name: value" lines (mesh-info and the relief summary print it).
std::string mesh_report_text(const MeshReport& report);
}  // namespace basso
