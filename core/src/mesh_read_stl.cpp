// STL reader. Binary: 80-byte header, uint32 little-endian triangle count n, then n records of 50
// bytes (normal, three vertices as float32, uint16 attribute); the file must be exactly
// 84 + 50 n bytes. ASCII: `solid` followed by any whitespace (space, tab, CR, LF) or nothing,
// facets of `vertex x y z` lines. A file that starts with `solid` but whose size matches its
// binary count is binary (many exporters write "solid" into binary headers). Normals are ignored:
// orientation comes from the vertex order.
#include <bit>
#include <cstring>

#include "mesh_readers.h"

namespace basso::mesh_detail {
namespace {

Result<Mesh> read_binary(std::string_view b, const std::string& name,
                         const MeshLoadOptions& options) {
  std::uint32_t n = 0;
  std::memcpy(&n, b.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = std::byteswap(n);
  const std::uint64_t need = 84 + 50ull * n;
  if (b.size() < need)
    return mesh_error(name, "truncated binary STL: the header declares " + std::to_string(n) +
                                " triangles (" + std::to_string(need) +
                                " bytes) but the file has " + std::to_string(b.size()) + " bytes");
  if (n == 0) return mesh_error(name, "binary STL with no triangles");
  if (n > options.max_triangles) return too_many_triangles(name, n, options);
  Mesh mesh;
  mesh.vertices.resize(3ull * n);
  mesh.triangles.resize(n);
  const char* p = b.data() + 84 + 12;
  for (std::uint32_t t = 0; t < n; ++t, p += 50) {
    std::memcpy(mesh.vertices[3ull * t].data(), p, 36);
    for (int k = 0; k < 3; ++k)
      if (!finite(mesh.vertices[3ull * t + k]))
        return mesh_error(
            name, "triangle " + std::to_string(t + 1) + " has a NaN or infinite coordinate");
    mesh.triangles[t] = {3 * t, 3 * t + 1, 3 * t + 2};
  }
  if constexpr (std::endian::native == std::endian::big)
    for (Vec3f& v : mesh.vertices)
      for (float& x : v) x = std::bit_cast<float>(std::byteswap(std::bit_cast<std::uint32_t>(x)));
  return mesh;
}

Result<Mesh> read_ascii(std::string_view b, const std::string& name,
                        const MeshLoadOptions& options) {
  Mesh mesh;
  LineReader lines(b);
  std::string_view line;
  std::vector<std::uint32_t> loop;  // the current facet's vertices
  bool in_facet = false;
  int facet_line = 0;
  while (lines.next(line)) {
    std::string_view rest = line;
    const std::string_view word = next_token(rest);
    if (word == "facet") {
      if (in_facet)
        return mesh_error(name, "'facet' inside a facet (missing 'endfacet')", lines.number());
      in_facet = true;
      facet_line = lines.number();
      loop.clear();
    } else if (word == "vertex") {
      if (!in_facet) return mesh_error(name, "'vertex' outside a facet", lines.number());
      Vec3f v{};
      for (float& x : v)
        if (!parse_number(next_token(rest), x))
          return mesh_error(name, "'vertex' needs three numbers", lines.number());
      if (!finite(v)) return mesh_error(name, "a NaN or infinite coordinate", lines.number());
      loop.push_back(static_cast<std::uint32_t>(mesh.vertices.size()));
      mesh.vertices.push_back(v);
    } else if (word == "endfacet") {
      if (!in_facet) return mesh_error(name, "'endfacet' without 'facet'", lines.number());
      if (loop.size() < 3)
        return mesh_error(name, "a facet with " + std::to_string(loop.size()) + " vertices",
                          facet_line);
      triangulate_polygon(mesh.vertices, loop, mesh.triangles);
      if (mesh.triangles.size() > options.max_triangles)
        return too_many_triangles(name, mesh.triangles.size(), options);
      in_facet = false;
    } else if (word == "solid" || word == "endsolid" || word == "outer" || word == "endloop" ||
               word.empty()) {
      continue;
    } else {
      return mesh_error(name, "unexpected '" + std::string(word.substr(0, 40)) + "' in ASCII STL",
                        lines.number());
    }
  }
  if (in_facet)
    return mesh_error(name, "truncated ASCII STL: the last facet has no 'endfacet'", facet_line);
  if (mesh.triangles.empty()) return mesh_error(name, "ASCII STL with no triangles");
  return mesh;
}

}  // namespace

Result<Mesh> read_stl(std::string_view b, const std::string& name, const MeshLoadOptions& options) {
  const bool solid = b.substr(0, 5) == "solid" && (b.size() == 5 || is_space(b[5]));
  if (b.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, b.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n = std::byteswap(n);
    if (b.size() == 84 + 50ull * n || !solid) return read_binary(b, name, options);
  }
  if (solid) return read_ascii(b, name, options);
  return mesh_error(name, "not an STL file: " + std::to_string(b.size()) +
                              " bytes, too short for a binary STL and not starting with 'solid'");
}

}  // namespace basso::mesh_detail
