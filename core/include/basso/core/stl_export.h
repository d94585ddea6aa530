#pragma once
// Binary STL export of a heightfield as a closed, watertight solid, in mm:
//  - top: the relief surface, two triangles per grid cell (diagonal from (r, c) to (r+1, c+1));
//  - four side walls, two triangles per boundary segment, from the surface down to the base;
//  - a flat base at z = min(height) − base_thickness_mm, triangulated as a fan from its centre to
//    every boundary segment (no T-junctions with the walls).
// Every triangle is wound counter-clockwise seen from outside, its normal points outwards, and
// every edge is shared by exactly two triangles (once in each direction). Triangle count:
// 2(R−1)(C−1) + 6(R−1) + 6(C−1). Vertex (r, c) is at (Heightfield::x_mm(c), y_mm(r), height).
// The mask is not used: background samples are part of the solid at their height.
//
// The file is written row by row through a fixed buffer: memory stays O(cols) whatever the size.

#include <cstdint>
#include <string>

#include "basso/base/error.h"
#include "basso/core/heightfield.h"

namespace basso {

struct StlOptions {
  // Thickness of the solid under the relief's lowest point, mm. Default 2, range (0, 10000].
  double base_thickness_mm = 2.0;
  // Text in the 80-byte header (truncated to 80 bytes; must not start with "solid", which would
  // make readers take it for ASCII STL — such a name is prefixed with "basso ").
  std::string header = "basso relief, binary STL, units mm";
};

struct StlSummary {
  std::uint64_t triangles = 0;
  double min_x_mm = 0, min_y_mm = 0, min_z_mm = 0;  // bounding box of the solid
  double max_x_mm = 0, max_y_mm = 0, max_z_mm = 0;
};

// The number of triangles write_stl writes for a rows x cols field.
std::uint64_t stl_triangle_count(int rows, int cols);

// Writes the solid to `path`. Errors: invalid_argument for fields under 2 x 2 samples, non-finite
// heights, pitch <= 0, base thickness out of range (field named), more than 2^32 - 1 triangles;
// io_error (names the file) when it cannot be written — a partial file is removed.
Result<StlSummary> write_stl(const Heightfield& field, const std::string& path,
                             const StlOptions& options = {});

}  // namespace basso
