#pragma once
// Mesh files: STL (binary, and ASCII whose `solid` is followed by any whitespace), OBJ (polygons,
// negative = relative indices; non-convex faces by ear clipping), PLY (ASCII, binary little- and
// big-endian) and OFF. basso's own readers (docs/architecture.md, "Mesh input", says why not
// assimp): every count a header declares is checked against the bytes the file holds BEFORE
// anything is allocated, so a header promising billions of vertices is refused at once.
//
// What a loader returns is the file's mesh as written (polygons triangulated, nothing welded):
// clean_mesh (mesh_clean.h) welds and drops zero-area triangles. Every error is bad_format (or
// too_large, file_not_found, file_unreadable) with Error::file naming the file and, in text
// formats, Error::line the line.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "basso/base/error.h"
#include "basso/core/mesh.h"

namespace basso {

enum class MeshFormat { stl, obj, ply, off };
std::string_view to_string(MeshFormat format);

struct MeshLoadOptions {
  // Files (or uploads) larger than this are refused before they are read. Bytes, default 1 GiB,
  // range > 0.
  std::uint64_t max_bytes = 1ull << 30;
  // Meshes with more triangles (after triangulating polygons) are refused as too_large. Default
  // 20 million, range > 0.
  std::uint64_t max_triangles = 20'000'000;
};

// The format from the name's extension (.stl, .obj, .ply, .off; any case), or nullopt.
std::optional<MeshFormat> mesh_format_from_name(std::string_view name);
// The format from the first bytes: "ply" line, "OFF", ASCII or binary STL, OBJ statements; nullopt
// when none fits.
std::optional<MeshFormat> sniff_mesh_format(std::string_view bytes);

// Parses bytes of the given format; `name` is what errors call the file.
Result<Mesh> parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name,
                        const MeshLoadOptions& options = {});
// Reads `path` (format by extension, else by content). Errors: file_not_found, file_unreadable,
// too_large (bytes or triangles), bad_format (empty, not a mesh, truncated, counts larger than the
// file, indices out of range or 0 in OBJ, NaN/inf coordinates, no triangles).
Result<Mesh> load_mesh(const std::string& path, const MeshLoadOptions& options = {});

}  // namespace basso
