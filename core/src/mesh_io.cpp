// Mesh file dispatch: format by name or content, size limits, reading the file whole.
#include "basso/core/mesh_io.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "mesh_readers.h"

namespace basso {

std::string_view to_string(MeshFormat format) {
  switch (format) {
    case MeshFormat::stl:
      return "STL";
    case MeshFormat::obj:
      return "OBJ";
    case MeshFormat::ply:
      return "PLY";
    case MeshFormat::off:
      return "OFF";
  }
  return "?";
}

std::optional<MeshFormat> mesh_format_from_name(std::string_view name) {
  const auto dot = name.find_last_of('.');
  if (dot == std::string_view::npos) return std::nullopt;
  std::string ext(name.substr(dot + 1));
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == "stl") return MeshFormat::stl;
  if (ext == "obj") return MeshFormat::obj;
  if (ext == "ply") return MeshFormat::ply;
  if (ext == "off") return MeshFormat::off;
  return std::nullopt;
}

std::optional<MeshFormat> sniff_mesh_format(std::string_view b) {
  auto starts = [&](std::string_view s) { return b.substr(0, s.size()) == s; };
  if (starts("ply") && b.size() > 3 && (b[3] == '\n' || b[3] == '\r')) return MeshFormat::ply;
  if (starts("OFF") || starts("COFF")) return MeshFormat::off;
  if (b.size() >= 84) {  // binary STL: 80-byte header, uint32 count, 50 bytes per triangle
    std::uint32_t n = 0;
    std::memcpy(&n, b.data() + 80, 4);
    if (b.size() == 84 + 50ull * n) return MeshFormat::stl;
  }
  if (starts("solid") && (b.size() == 5 || mesh_detail::is_space(b[5]))) return MeshFormat::stl;
  // OBJ: the first statement that is not a comment or blank is one OBJ knows.
  mesh_detail::LineReader lines(b.substr(0, std::min<std::size_t>(b.size(), 4096)));
  std::string_view line;
  while (lines.next(line)) {
    std::string_view rest = line;
    const std::string_view word = mesh_detail::next_token(rest);
    if (word.empty() || word.front() == '#') continue;
    for (const char* w : {"v", "vn", "vt", "f", "o", "g", "mtllib", "usemtl", "s"})
      if (word == w) return MeshFormat::obj;
    break;
  }
  return std::nullopt;
}

Result<Mesh> parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name,
                        const MeshLoadOptions& options) {
  if (bytes.empty()) return mesh_detail::mesh_error(name, "empty file: no triangles");
  if (bytes.size() > options.max_bytes)
    return fail(ErrorCode::too_large,
                "the mesh file has " + std::to_string(bytes.size()) + " bytes, over the limit of " +
                    std::to_string(options.max_bytes),
                name);
  switch (format) {
    case MeshFormat::stl:
      return mesh_detail::read_stl(bytes, name, options);
    case MeshFormat::obj:
      return mesh_detail::read_obj(bytes, name, options);
    case MeshFormat::ply:
      return mesh_detail::read_ply(bytes, name, options);
    case MeshFormat::off:
      return mesh_detail::read_off(bytes, name, options);
  }
  return mesh_detail::mesh_error(name, "unknown mesh format");
}

Result<Mesh> load_mesh(const std::string& path, const MeshLoadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    return fail(ErrorCode::file_not_found, "no such file", path);
  if (std::filesystem::is_directory(path, ec))
    return fail(ErrorCode::file_unreadable, "is a directory", path);
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return fail(ErrorCode::file_unreadable, "cannot read its size: " + ec.message(), path);
  if (size > options.max_bytes)
    return fail(ErrorCode::too_large,
                "the mesh file has " + std::to_string(size) + " bytes, over the limit of " +
                    std::to_string(options.max_bytes),
                path);
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::file_unreadable, "cannot open the file", path);
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uint64_t>(in.gcount()) != size)
    return fail(ErrorCode::file_unreadable, "read failed", path);
  if (bytes.empty()) return mesh_detail::mesh_error(path, "empty file: no triangles");
  auto format = mesh_format_from_name(path);
  if (!format) format = sniff_mesh_format(bytes);
  if (!format)
    return fail(ErrorCode::bad_format, "not a mesh file basso reads (STL, OBJ, PLY or OFF)", path);
  return parse_mesh(bytes, *format, path, options);
}

namespace mesh_detail {

std::unexpected<Error> too_many_triangles(const std::string& name, std::uint64_t count,
                                          const MeshLoadOptions& options) {
  return fail(ErrorCode::too_large,
              "the mesh has " + std::to_string(count) + " triangles, over the limit of " +
                  std::to_string(options.max_triangles),
              name);
}

}  // namespace mesh_detail
}  // namespace basso
