// `basso mesh-info MODEL [--weld-tolerance T] [--max-triangles N] [--repair]`: loads a 3D model
// the way `basso relief` does (read, weld, drop zero-area triangles) and prints the report:
// triangles, welded vertices, boundary loops, non-manifold edges; with --repair also what CGAL's
// repair did (orientation, stitching, holes filled, self-intersections) and the report after it.
// Exit 0, or 2 for a bad model.
#include <iostream>

#include "args.h"
#include "basso/core/mesh_clean.h"
#include "basso/core/mesh_io.h"
#include "basso/core/mesh_repair.h"
#include "model_options.h"

namespace basso::cli {

int run_mesh_info(std::span<const std::string> args) {
  ArgParser p(
      "basso mesh-info MODEL [options]   (MODEL: .stl, .obj, .ply or .off)",
      "Loads a 3D model as `basso relief` does (welds vertices, drops zero-area triangles) and\n"
      "prints what it found: triangles, welded vertices, boundary loops, non-manifold edges.");
  add_model_load_options(p);
  p.positionals(1, 1).flag(
      "repair", "also repair with CGAL (orient, stitch, fill holes, count self-intersections)");
  auto a = p.parse_or_help(args, "mesh-info");
  if (!a) return a.error();
  MeshCleanOptions clean;
  MeshLoadOptions load;
  if (auto read = read_model_load_options(*a, load, clean); !read)
    return report_error("mesh-info", read.error());
  const std::string& path = a->positional[0];
  auto mesh = load_mesh(path, load);
  if (!mesh) return report_error("mesh-info", mesh.error());
  auto cleaned = clean_mesh(*mesh, path, clean);
  if (!cleaned) {
    Error e = cleaned.error();
    if (e.field == "weld_tolerance") e.field = "--weld-tolerance";
    return report_error("mesh-info", e);
  }
  std::cout << path << "\n" << mesh_report_text(cleaned->report);
  if (!a->has("repair")) return 0;
  MeshRepairReport rr;
  auto repaired = repair_mesh(cleaned->mesh, {}, &rr);
  if (!repaired) return report_error("mesh-info", repaired.error());
  auto after = clean_mesh(*repaired, path, clean);
  if (!after) return report_error("mesh-info", after.error());
  std::cout << "repair (CGAL Polygon Mesh Processing):\n"
            << "  orientation consistent: "
            << (rr.oriented ? "yes" : "no, points duplicated on non-manifold edges")
            << "\n  duplicated points: " << rr.duplicated_points
            << "\n  stitched border edges: " << rr.stitched
            << "\n  holes filled: " << rr.holes_filled
            << "\n  holes left (too large): " << rr.holes_left
            << "\n  self-intersecting triangle pairs: " << rr.self_intersections
            << "\nafter repair:\n"
            << mesh_report_text(after->report);
  return 0;
}

}  // namespace basso::cli
