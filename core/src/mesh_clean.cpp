// Welding and zero-area triangle removal (mesh_clean.h).
//  1. Exact weld: corners with bit-identical coordinates (-0 taken as +0) become one vertex.
//  2. Tolerance weld: each remaining vertex, in file order, is merged into the first kept vertex
//     within tol = weld_tolerance × diagonal (Euclidean). Kept vertices are bucketed in cells of
//     size 2·tol, so every vertex within tol of a point lies in one of the 2×2×2 cells nearest it.
//  3. Triangles with a repeated corner or area <= area_tolerance × diagonal² are dropped, then
//     vertices no triangle uses.
#include "basso/core/mesh_clean.h"

#include <bit>
#include <cmath>
#include <cstring>

#include "mesh_hash.h"

namespace basso {
namespace {

using mesh_detail::mix64;
constexpr std::uint32_t kNone = 0xFFFFFFFFu;

std::uint64_t bits_hash(const Vec3f& v) {
  std::uint32_t b[3];
  for (int k = 0; k < 3; ++k) b[k] = std::bit_cast<std::uint32_t>(v[k] == 0.0f ? 0.0f : v[k]);
  return mix64((std::uint64_t(b[0]) << 32 | b[1]) ^ mix64(b[2]));
}
bool same(const Vec3f& a, const Vec3f& b) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }

// remap[i] = index of input vertex i in `unique`. The table starts at a quarter of the corners
// (a triangle soup repeats each vertex ~6 times) and doubles when half full, so it stays small
// enough to be cached.
void weld_exact(const std::vector<Vec3f>& in, std::vector<Vec3f>& unique,
                std::vector<std::uint32_t>& remap) {
  std::size_t size = mesh_detail::table_size_for(in.size() / 4);
  std::vector<std::uint32_t> slots(size, kNone);
  auto place = [&](std::uint32_t u) {
    std::size_t s = bits_hash(unique[u]) & (size - 1);
    while (slots[s] != kNone) s = (s + 1) & (size - 1);
    slots[s] = u;
  };
  remap.resize(in.size());
  unique.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    std::size_t s = bits_hash(in[i]) & (size - 1);
    while (slots[s] != kNone && !same(unique[slots[s]], in[i])) s = (s + 1) & (size - 1);
    if (slots[s] != kNone) {
      remap[i] = slots[s];
      continue;
    }
    remap[i] = slots[s] = static_cast<std::uint32_t>(unique.size());
    unique.push_back(in[i]);
    if (2 * unique.size() > size) {
      size *= 2;
      slots.assign(size, kNone);
      for (std::uint32_t u = 0; u < unique.size(); ++u) place(u);
    }
  }
}

// Merges vertices within tol; remap[i] = the kept vertex i goes to (an index into `v`): the
// first kept one (smallest index) within tol. Cells are 8·tol wide, so a vertex needs a
// neighbouring cell along an axis only within tol of that face (1/4 of the time), not always.
void weld_tolerance(const std::vector<Vec3f>& v, const Box3& box, double tol,
                    std::vector<std::uint32_t>& remap) {
  remap.resize(v.size());
  constexpr double kCells = 8;  // cell size in units of tol
  const double cell = kCells * tol, near_face = 1 / kCells + 1e-9;
  const std::size_t size = mesh_detail::table_size_for(v.size());
  std::vector<std::uint32_t> head(size, kNone), next(v.size(), kNone);
  auto bucket = [&](std::int64_t cx, std::int64_t cy, std::int64_t cz) {
    return mix64(static_cast<std::uint64_t>(cx) * 0x9E3779B97F4A7C15ull ^
                 mix64(static_cast<std::uint64_t>(cy)) ^ (static_cast<std::uint64_t>(cz) << 21)) &
           (size - 1);
  };
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::int64_t c[3], lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      const double g = (double(v[i][k]) - box.min[k]) / cell;
      c[k] = static_cast<std::int64_t>(std::floor(g));
      const double f = g - double(c[k]);
      lo[k] = f < near_face ? -1 : 0;
      hi[k] = f > 1 - near_face ? 1 : 0;
    }
    std::uint32_t found = kNone;
    for (std::int64_t dx = lo[0]; dx <= hi[0]; ++dx)
      for (std::int64_t dy = lo[1]; dy <= hi[1]; ++dy)
        for (std::int64_t dz = lo[2]; dz <= hi[2]; ++dz)
          for (std::uint32_t j = head[bucket(c[0] + dx, c[1] + dy, c[2] + dz)]; j != kNone;
               j = next[j]) {
            if (j >= found) continue;
            double d2 = 0;
            for (int k = 0; k < 3; ++k)
              d2 += (double(v[i][k]) - v[j][k]) * (double(v[i][k]) - v[j][k]);
            if (d2 <= tol * tol) found = j;
          }
    if (found != kNone) {
      remap[i] = found;
      continue;
    }
    remap[i] = static_cast<std::uint32_t>(i);
    const std::size_t b = bucket(c[0], c[1], c[2]);
    next[i] = head[b];
    head[b] = static_cast<std::uint32_t>(i);
  }
}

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
