// Edge counts of a mesh (mesh_clean.h, count_topology): every undirected edge with the number of
// triangles using it, from an open-addressing table keyed by (min, max) vertex index; boundary
// loops are the connected components of the boundary edges (union–find over their vertices).
#include <cstdio>
#include <numeric>
#include <string>

#include "basso/core/mesh_clean.h"
#include "mesh_hash.h"

namespace basso {
namespace {

struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  bool unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent[a] = b;
    return true;
  }
};

}  // namespace

void count_topology(const Mesh& mesh, MeshReport& report) {
  constexpr std::uint64_t kEmpty = ~0ull;
  const std::size_t size = mesh_detail::table_size_for(mesh.triangles.size() * 3 / 2 + 1);
  std::vector<std::uint64_t> keys(size, kEmpty);
  std::vector<std::uint32_t> uses(size, 0);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      const std::uint64_t key = a < b ? (std::uint64_t(a) << 32 | b) : (std::uint64_t(b) << 32 | a);
      std::size_t s = mesh_detail::mix64(key) & (size - 1);
      while (keys[s] != kEmpty && keys[s] != key) s = (s + 1) & (size - 1);
      keys[s] = key;
      ++uses[s];
    }
  report.edges = report.boundary_edges = report.non_manifold_edges = report.boundary_loops = 0;
  DisjointSets sets(mesh.vertices.size());
  std::vector<std::uint8_t> on_boundary(mesh.vertices.size(), 0);
  std::uint64_t boundary_vertices = 0, unions = 0;
  for (std::size_t s = 0; s < size; ++s) {
    if (keys[s] == kEmpty) continue;
    ++report.edges;
    if (uses[s] > 2) ++report.non_manifold_edges;
    if (uses[s] != 1) continue;
    ++report.boundary_edges;
    const auto a = static_cast<std::uint32_t>(keys[s] >> 32),
               b = static_cast<std::uint32_t>(keys[s]);
    for (std::uint32_t v : {a, b})
      if (!on_boundary[v]) {
        on_boundary[v] = 1;
        ++boundary_vertices;
      }
    unions += sets.unite(a, b);
  }
  report.boundary_loops = boundary_vertices - unions;  // components of the boundary-edge graph
}

}  // namespace basso

namespace basso {

std::string mesh_report_text(const MeshReport& r) {
  auto line = [](const char* name, std::uint64_t v) {
    return std::string(name) + ": " + std::to_string(v) + "\n";
  };
  std::string out =
      line("triangles", r.triangles) + line("vertices", r.vertices) +
      line("input triangles", r.input_triangles) + line("input vertices", r.input_vertices) +
      line("welded vertices", r.welded_vertices) +
      line("dropped zero-area triangles", r.dropped_triangles) +
      line("unused vertices", r.unused_vertices) + line("edges", r.edges) +
      line("boundary edges", r.boundary_edges) + line("boundary loops", r.boundary_loops) +
      line("non-manifold edges", r.non_manifold_edges);
  out += std::string("closed: ") + (r.closed() ? "yes" : "no") + "\n";
  char diag[64];
  std::snprintf(diag, sizeof diag, "bounding-box diagonal: %.6g (model units)\n", r.diagonal);
  return out + diag;
}

}  // namespace basso
