// Welding and zero-area triangle removal (mesh_clean.h).
//  1. Exact weld: corners with bit-identical coordinates (-0 taken as +0) become one vertex.
//  2. Tolerance weld: each remaining vertex, in file order, is merged into the first kept vertex
//     within tol = weld_tolerance × diagonal (Euclidean). Both welds run in parallel with results
//     independent of the thread count (mesh_weld.cpp).
//  3. Triangles with a repeated corner or area <= area_tolerance × diagonal² are dropped, then
//     vertices no triangle uses.
#include "basso/core/mesh_clean.h"

#include <cmath>

#include "mesh_weld.h"

namespace basso {
namespace {

using mesh_detail::weld_exact;
using mesh_detail::weld_tolerance;
constexpr std::uint32_t kNone = 0xFFFFFFFFu;

double twice_area(const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
  const double w[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
  const double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2],
               z = u[0] * w[1] - u[1] * w[0];
  return std::sqrt(x * x + y * y + z * z);
}

}  // namespace

Result<CleanMesh> clean_mesh(const Mesh& mesh, const std::string& name,
                             const MeshCleanOptions& options) {
  if (!(options.weld_tolerance >= 0 && options.weld_tolerance <= 1e-2)) {
    Error e{ErrorCode::invalid_argument, "weld tolerance must be in [0, 0.01] of the diagonal"};
    e.field = "weld_tolerance";
    return std::unexpected(e);
  }
  if (!(options.area_tolerance >= 0 && options.area_tolerance <= 1e-3)) {
    Error e{ErrorCode::invalid_argument,
            "area tolerance must be in [0, 0.001] of the diagonal squared"};
    e.field = "area_tolerance";
    return std::unexpected(e);
  }
  if (mesh.triangles.empty()) return fail(ErrorCode::bad_format, "no triangles", name);
  CleanMesh out;
  MeshReport& r = out.report;
  r.input_vertices = mesh.vertices.size();
  r.input_triangles = mesh.triangles.size();
  const Box3 box = bounding_box(mesh);
  r.diagonal = box.diagonal();

  std::vector<Vec3f> unique;
  std::vector<std::uint32_t> exact, near;
  weld_exact(mesh.vertices, unique, exact);
  const double tol = options.weld_tolerance * r.diagonal;
  if (tol > 0)
    weld_tolerance(unique, box, tol, near);
  else {
    near.resize(unique.size());
    for (std::size_t i = 0; i < near.size(); ++i) near[i] = static_cast<std::uint32_t>(i);
  }
  // Keep the triangles with three distinct corners and some area, then only the used vertices.
  const double min_twice_area = 2 * options.area_tolerance * r.diagonal * r.diagonal;
  std::vector<std::uint32_t> index(unique.size(), kNone);
  out.mesh.triangles.reserve(mesh.triangles.size());
  for (const Triangle& t : mesh.triangles) {
    Triangle w{near[exact[t[0]]], near[exact[t[1]]], near[exact[t[2]]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2] ||
        twice_area(unique[w[0]], unique[w[1]], unique[w[2]]) <= min_twice_area) {
      ++r.dropped_triangles;
      continue;
    }
    for (std::uint32_t& i : w) {
      if (index[i] == kNone) {
        index[i] = static_cast<std::uint32_t>(out.mesh.vertices.size());
        out.mesh.vertices.push_back(unique[i]);
      }
      i = index[i];
    }
    out.mesh.triangles.push_back(w);
  }
  std::uint64_t kept_after_weld = 0;
  for (std::size_t i = 0; i < near.size(); ++i) kept_after_weld += near[i] == i;
  r.welded_vertices = r.input_vertices - kept_after_weld;
  r.vertices = out.mesh.vertices.size();
  r.unused_vertices = kept_after_weld - r.vertices;
  r.triangles = out.mesh.triangles.size();
  if (out.mesh.triangles.empty())
    return fail(
        ErrorCode::bad_format,
        "every triangle has zero area (degenerate-only mesh: " + std::to_string(r.input_triangles) +
            " triangles, none left after welding): no triangles",
        name);
  count_topology(out.mesh, r);
  return out;
}

}  // namespace basso
