// repair_mesh (mesh_repair.h) with CGAL 5.5 Polygon Mesh Processing. The only CGAL translation
// unit of basso: CGAL headers cost 20–60 s and over 1 GB to compile, so nothing else includes it.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <iterator>
#include <string>
#include <vector>

#include "basso/core/mesh_repair.h"

namespace basso {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

std::size_t cycle_length(const SurfaceMesh& sm, SurfaceMesh::Halfedge_index h) {
  std::size_t n = 0;
  for (auto it : CGAL::halfedges_around_face(h, sm)) {
    (void)it;
    ++n;
  }
  return n;
}

}  // namespace

Result<Mesh> repair_mesh(const Mesh& mesh, const MeshRepairOptions& options,
                         MeshRepairReport* report) {
  if (options.max_hole_edges < 3 || options.max_hole_edges > 100000) {
    Error e{ErrorCode::invalid_argument, "max_hole_edges must be in [3, 100000]"};
    e.field = "max_hole_edges";
    return std::unexpected(e);
  }
  if (mesh.triangles.empty()) return fail(ErrorCode::bad_format, "no triangles");
  MeshRepairReport r;
  const char* step = "repair_polygon_soup";
  try {
    std::vector<Point> points;
    points.reserve(mesh.vertices.size());
    for (const Vec3f& v : mesh.vertices) points.emplace_back(v[0], v[1], v[2]);
    std::vector<std::vector<std::size_t>> polygons;
    polygons.reserve(mesh.triangles.size());
    for (const Triangle& t : mesh.triangles) polygons.push_back({t[0], t[1], t[2]});
    PMP::repair_polygon_soup(points, polygons);
    step = "orient_polygon_soup";
    const std::size_t before = points.size();
    r.oriented = PMP::orient_polygon_soup(points, polygons);
    r.duplicated_points = points.size() - before;
    step = "polygon_soup_to_polygon_mesh";
    SurfaceMesh sm;
    PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
    step = "stitch_borders";
    r.stitched = PMP::stitch_borders(sm);
    if (options.fill_holes) {
      step = "triangulate_hole";
      std::vector<SurfaceMesh::Halfedge_index> cycles;
      PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
      for (auto h : cycles) {
        if (cycle_length(sm, h) > options.max_hole_edges) {
          ++r.holes_left;
          continue;
        }
        std::vector<SurfaceMesh::Face_index> added;
        PMP::triangulate_hole(sm, h, std::back_inserter(added));
        r.holes_filled += !added.empty();
      }
    }
    step = "triangulate_faces";
    PMP::triangulate_faces(sm);
    if (options.find_self_intersections) {
      step = "self_intersections";
      std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
      PMP::self_intersections(sm, std::back_inserter(pairs));
      r.self_intersections = pairs.size();
    }
    Mesh out;
    std::vector<std::uint32_t> index(sm.number_of_vertices() + sm.number_of_removed_vertices(), 0);
    for (auto v : sm.vertices()) {
      index[v.idx()] = static_cast<std::uint32_t>(out.vertices.size());
      const Point& p = sm.point(v);
      out.vertices.push_back(
          {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
    }
    for (auto f : sm.faces()) {
      Triangle t{};
      int k = 0;
      for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
        if (k < 3) t[static_cast<std::size_t>(k++)] = index[v.idx()];
      if (k == 3) out.triangles.push_back(t);
    }
    r.triangles = out.triangles.size();
    if (report) *report = r;
    if (out.triangles.empty()) return fail(ErrorCode::bad_format, "no triangles left after repair");
    return out;
  } catch (const std::exception& e) {
    return fail(ErrorCode::internal,
                std::string("mesh repair failed in CGAL's ") + step + ": " + e.what());
  }
}

}  // namespace basso
