#pragma once
// Mesh: a triangle mesh as basso's mesh loaders produce it and the mesh relief reads it. A plain
// value type — vertex positions and triangles as index triples — with no units (model units; the
// relief fits the model to the requested size in mm) and no topology kept beyond the triangles.
//
// Invariants after load_mesh / clean_mesh (mesh_io.h, mesh_clean.h): every index < vertices.size(),
// every coordinate finite, no triangle repeats a vertex. Orientation and manifoldness are not
// promised: real meshes are open, non-manifold and self-intersecting, and the relief does not need
// a watertight mesh.

#include <array>
#include <cstdint>
#include <vector>

namespace basso {

using Vec3f = std::array<float, 3>;
using Triangle = std::array<std::uint32_t, 3>;

struct Mesh {
  std::vector<Vec3f> vertices;      // positions, model units
  std::vector<Triangle> triangles;  // counter-clockwise seen from outside where the file says so

  bool empty() const { return triangles.empty(); }
  friend bool operator==(const Mesh&, const Mesh&) = default;
};

struct Box3 {
  Vec3f min{0, 0, 0};
  Vec3f max{0, 0, 0};
  double diagonal() const;  // length of max - min
};
// Bounding box of the vertices used by triangles ({0,0,0}–{0,0,0} for an empty mesh).
Box3 bounding_box(const Mesh& mesh);

}  // namespace basso
