// Edge counts of a mesh (mesh_clean.h, count_topology): every undirected edge with the number of
// triangles using it, from the edges filed under their smaller vertex (a counting sort); boundary
// loops are the connected components of the boundary edges (union–find over their vertices).
#include <algorithm>
#include <cstdio>
#include <numeric>
#include <string>

#include "basso/core/mesh_clean.h"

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
  const std::size_t n = mesh.vertices.size();
  // Every triangle edge (a < b) filed under a by a counting sort, then each vertex's list sorted:
  // a run of equal b is one edge, its length the triangles using it.
  std::vector<std::size_t> start(n + 1, 0);
  auto edge = [](const Triangle& t, int k) { return std::minmax(t[k], t[(k + 1) % 3]); };
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++start[edge(t, k).first + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<std::uint32_t> other(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto [a, b] = edge(t, k);
      other[fill[a]++] = b;
    }
  report.edges = report.boundary_edges = report.non_manifold_edges = report.boundary_loops = 0;
  DisjointSets sets(n);
  std::vector<std::uint8_t> on_boundary(n, 0);
  std::uint64_t boundary_vertices = 0, unions = 0;
  for (std::uint32_t a = 0; a < n; ++a) {
    const auto first = other.begin() + static_cast<std::ptrdiff_t>(start[a]);
    const auto last = other.begin() + static_cast<std::ptrdiff_t>(start[a + 1]);
    std::sort(first, last);
    for (auto run = first; run != last;) {
      const std::uint32_t b = *run;
      const auto end = std::find_if(run, last, [b](std::uint32_t x) { return x != b; });
      const auto uses = end - run;
      run = end;
      ++report.edges;
      if (uses > 2) ++report.non_manifold_edges;
      if (uses != 1) continue;
      ++report.boundary_edges;
      for (std::uint32_t v : {a, b})
        if (!on_boundary[v]) {
          on_boundary[v] = 1;
          ++boundary_vertices;
        }
      unions += sets.unite(a, b);
    }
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
