#pragma once
// Private to basso_core: the per-format mesh readers behind parse_mesh, and the helpers they share
// (line and token scanning, number parsing, error text, polygon triangulation).

#include <charconv>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "basso/core/mesh_io.h"

namespace basso::mesh_detail {

Result<Mesh> read_stl(std::string_view bytes, const std::string& name,
                      const MeshLoadOptions& options);
Result<Mesh> read_obj(std::string_view bytes, const std::string& name,
                      const MeshLoadOptions& options);
Result<Mesh> read_ply(std::string_view bytes, const std::string& name,
                      const MeshLoadOptions& options);
Result<Mesh> read_off(std::string_view bytes, const std::string& name,
                      const MeshLoadOptions& options);

// bad_format naming the file (and the line, when > 0).
inline std::unexpected<Error> mesh_error(const std::string& name, std::string message,
                                         int line = 0) {
  return fail(ErrorCode::bad_format, std::move(message), name, line);
}
std::unexpected<Error> too_many_triangles(const std::string& name, std::uint64_t count,
                                          const MeshLoadOptions& options);

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

// Lines of a text file, numbered from 1; a final line without '\n' counts.
class LineReader {
 public:
  explicit LineReader(std::string_view text, std::size_t start = 0) : text_(text), pos_(start) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    pos_ = end == std::string_view::npos ? stop : stop + 1;  // never past the end (position())
    ++number_;
    return true;
  }
  int number() const { return number_; }
  std::size_t position() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_;
  int number_ = 0;
};

// The next whitespace-separated token of `rest` (consumed), or "" at the end.
inline std::string_view next_token(std::string_view& rest) {
  std::size_t i = 0;
  while (i < rest.size() && is_space(rest[i])) ++i;
  std::size_t j = i;
  while (j < rest.size() && !is_space(rest[j])) ++j;
  const std::string_view token = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return token;
}

// A whole token as a number; false when it is not one (or has trailing characters).
template <class T>
bool parse_number(std::string_view token, T& out) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size();
}

// "line N: coordinate 'x' is not finite" style check of a parsed vertex.
inline bool finite(const Vec3f& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// Appends the triangles of a simple polygon (indices into `vertices`, already checked) by ear
// clipping in the plane of its Newell normal, so non-convex faces come out right; triangles and
// convex quads take a fast path. A polygon that is not simple (self-intersecting, collinear)
// falls back to a fan for what ear clipping cannot cut.
void triangulate_polygon(const std::vector<Vec3f>& vertices, std::span<const std::uint32_t> polygon,
                         std::vector<Triangle>& out);

}  // namespace basso::mesh_detail
