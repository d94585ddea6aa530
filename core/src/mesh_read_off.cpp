// OFF reader (Geomview Object File Format, ASCII): a first line `OFF` (or COFF, NOFF, CNOFF —
// extra per-vertex values are skipped), then `vertices faces edges`, the vertices `x y z`, and
// the faces `n i0 … i(n-1)` (0-based, anything after the n indices, e.g. a colour, is skipped).
// `#` starts a comment. The declared counts are checked against the file size before allocating
// (each vertex line takes at least 6 bytes, "0 0 0\n", each face at least 8, "3 0 1 2\n").
#include "mesh_readers.h"

namespace basso::mesh_detail {
namespace {

// Tokens across lines, skipping comments; remembers the line of the last token.
class Tokens {
 public:
  explicit Tokens(std::string_view b) : lines_(b) {}
  bool next_line(std::string_view& rest) {  // the next non-empty, non-comment line
    std::string_view line;
    while (lines_.next(line)) {
      line = line.substr(0, line.find('#'));
      std::string_view probe = line;
      if (!next_token(probe).empty()) {
        rest = line;
        return true;
      }
    }
    return false;
  }
  int line() const { return lines_.number(); }
  std::size_t position() const { return lines_.position(); }

 private:
  LineReader lines_;
};

}  // namespace

Result<Mesh> read_off(std::string_view b, const std::string& name, const MeshLoadOptions& options) {
  Tokens tokens(b);
  std::string_view rest;
  if (!tokens.next_line(rest)) return mesh_error(name, "empty OFF file: no triangles");
  const std::string_view magic = next_token(rest);
  if (!magic.ends_with("OFF") || magic.find('4') != std::string_view::npos ||
      magic.find("ST") != std::string_view::npos)
    return mesh_error(name,
                      "not an OFF file (first word '" + std::string(magic.substr(0, 20)) + "')",
                      tokens.line());
  if (magic.starts_with("n"))
    return fail(ErrorCode::unsupported, "n-dimensional OFF is not supported", name);
  if (next_token(rest) == "BINARY")
    return fail(ErrorCode::unsupported, "binary OFF is not supported", name);
  std::string_view counts = rest;
  if (next_token(counts).empty() && !tokens.next_line(rest))
    return mesh_error(name, "OFF without counts");
  std::uint64_t nv = 0, nf = 0;
  if (!parse_number(next_token(rest), nv) || !parse_number(next_token(rest), nf))
    return mesh_error(name, "expected 'vertices faces edges' counts", tokens.line());
  const int count_line = tokens.line();
  const long double left = static_cast<long double>(b.size() - tokens.position());
  if (6.0L * nv + 8.0L * nf > left + 1)
    return mesh_error(name,
                      "the header declares " + std::to_string(nv) + " vertices and " +
                          std::to_string(nf) + " faces, more than the file's " +
                          std::to_string(b.size()) + " bytes can hold (truncated or corrupt file)",
                      count_line);
  if (nf == 0) return mesh_error(name, "OFF with no faces: no triangles", count_line);
  if (nf > options.max_triangles) return too_many_triangles(name, nf, options);
  if (nv >= 0xFFFFFFFFull) return mesh_error(name, "more than 2^32 - 1 vertices", count_line);
  Mesh mesh;
  mesh.vertices.resize(nv);
  for (Vec3f& v : mesh.vertices) {
    if (!tokens.next_line(rest))
      return mesh_error(name, "truncated OFF: fewer vertex lines than declared");
    for (float& x : v)
      if (!parse_number(next_token(rest), x))
        return mesh_error(name, "a vertex needs three numbers", tokens.line());
    if (!finite(v)) return mesh_error(name, "a NaN or infinite coordinate", tokens.line());
  }
  mesh.triangles.reserve(nf);
  std::vector<std::uint32_t> polygon;
  for (std::uint64_t f = 0; f < nf; ++f) {
    if (!tokens.next_line(rest))
      return mesh_error(name, "truncated OFF: fewer face lines than declared");
    std::uint64_t n = 0;
    if (!parse_number(next_token(rest), n) || n < 3)
      return mesh_error(name, "a face needs a corner count of at least 3", tokens.line());
    polygon.clear();
    for (std::uint64_t k = 0; k < n; ++k) {
      std::uint64_t i = 0;
      if (!parse_number(next_token(rest), i))
        return mesh_error(name, "fewer face indices than its count", tokens.line());
      if (i >= nv)
        return mesh_error(name,
                          "face index " + std::to_string(i) + " is out of range (" +
                              std::to_string(nv) + " vertices, indices start at 0)",
                          tokens.line());
      polygon.push_back(static_cast<std::uint32_t>(i));
    }
    triangulate_polygon(mesh.vertices, polygon, mesh.triangles);
    if (mesh.triangles.size() > options.max_triangles)
      return too_many_triangles(name, mesh.triangles.size(), options);
  }
  return mesh;
}

}  // namespace basso::mesh_detail
