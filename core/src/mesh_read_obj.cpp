// Wavefront OBJ reader: `v x y z [w]` and `f` statements (corners `i`, `i/t`, `i//n`, `i/t/n`);
// positive indices count from 1, negative ones back from the last vertex read so far, 0 is an
// error. Faces may refer to vertices defined later, so they are resolved after the whole file is
// read; polygons are then ear-clipped. Other statements (vt, vn, g, o, s, usemtl, mtllib, l, p)
// are ignored.
#include "mesh_readers.h"

namespace basso::mesh_detail {
namespace {

struct RawFaces {
  std::vector<std::int64_t> corners;  // absolute 1-based indices (negative ones resolved)
  std::vector<std::size_t> starts;    // face k = corners[starts[k] .. starts[k + 1])
  std::vector<int> lines;             // the line of face k
};

}  // namespace

Result<Mesh> read_obj(std::string_view b, const std::string& name, const MeshLoadOptions& options) {
  Mesh mesh;
  RawFaces faces;
  LineReader lines(b);
  std::string_view line;
  std::uint64_t triangle_estimate = 0;
  while (lines.next(line)) {
    std::string_view rest = line;
    const std::string_view word = next_token(rest);
    if (word == "v") {
      Vec3f v{};
      for (float& x : v)
        if (!parse_number(next_token(rest), x))
          return mesh_error(name, "'v' needs three numbers", lines.number());
      if (!finite(v)) return mesh_error(name, "a NaN or infinite coordinate", lines.number());
      if (mesh.vertices.size() >= 0xFFFFFFFFull)
        return mesh_error(name, "more than 2^32 - 1 vertices");
      mesh.vertices.push_back(v);
    } else if (word == "f") {
      faces.starts.push_back(faces.corners.size());
      faces.lines.push_back(lines.number());
      std::size_t count = 0;
      for (std::string_view corner = next_token(rest); !corner.empty();
           corner = next_token(rest), ++count) {
        std::int64_t index = 0;
        if (!parse_number(corner.substr(0, corner.find('/')), index))
          return mesh_error(
              name, "face corner '" + std::string(corner.substr(0, 40)) + "' is not an index",
              lines.number());
        if (index == 0)
          return mesh_error(name, "face index 0 (OBJ indices start at 1)", lines.number());
        if (index < 0) {
          index += static_cast<std::int64_t>(mesh.vertices.size()) + 1;
          if (index < 1)
            return mesh_error(name,
                              "relative face index " +
                                  std::string(corner.substr(0, corner.find('/'))) +
                                  " points before the first vertex (" +
                                  std::to_string(mesh.vertices.size()) + " read so far)",
                              lines.number());
        }
        faces.corners.push_back(index);
      }
      if (count < 3)
        return mesh_error(name,
                          "a face needs at least 3 corners, this has " + std::to_string(count),
                          lines.number());
      triangle_estimate += count - 2;
      if (triangle_estimate > options.max_triangles)
        return too_many_triangles(name, triangle_estimate, options);
    }
  }
  faces.starts.push_back(faces.corners.size());
  if (faces.lines.empty()) return mesh_error(name, "OBJ with no faces: no triangles");
  const auto vertex_count = static_cast<std::int64_t>(mesh.vertices.size());
  mesh.triangles.reserve(triangle_estimate);
  std::vector<std::uint32_t> polygon;
  for (std::size_t f = 0; f + 1 < faces.starts.size(); ++f) {
    polygon.clear();
    for (std::size_t k = faces.starts[f]; k < faces.starts[f + 1]; ++k) {
      if (faces.corners[k] > vertex_count)
        return mesh_error(name,
                          "face index " + std::to_string(faces.corners[k]) +
                              " is out of range (the file has " + std::to_string(vertex_count) +
                              " vertices)",
                          faces.lines[f]);
      polygon.push_back(static_cast<std::uint32_t>(faces.corners[k] - 1));
    }
    triangulate_polygon(mesh.vertices, polygon, mesh.triangles);
  }
  return mesh;
}

}  // namespace basso::mesh_detail
