#pragma once
// The web page's 3D data (docs/api.md, "3D data"): heightfields downsampled to float32 grids and
// toolpaths flattened to decimated polylines, in small little-endian binary formats the browser
// reads with a DataView — it never parses G-code or 16-bit PNGs.

#include <cstdint>
#include <string>
#include <vector>

#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::server {

// A downsampled heightfield. Cell (r, c) sits at x = origin_x_mm + c * pitch_x_mm,
// y = origin_y_mm + r * pitch_y_mm; row 0 is the lowest Y. NaN = background (outside the mask).
struct GridData {
  int rows = 0, cols = 0;
  double origin_x_mm = 0, origin_y_mm = 0, pitch_x_mm = 0, pitch_y_mm = 0;
  float z_min_mm = 0, z_max_mm = 0;  // over the non-NaN cells
  std::vector<float> z;              // rows * cols, row-major
};

// Block means of `field` so that neither side has more than max_cells cells (>= 2); blocks with
// no part sample are NaN. A field already small enough is copied (background → NaN).
GridData downsample(const Heightfield& field, int max_cells);

// "BGRD" u32 version=1, u32 cols, u32 rows, f32 origin_x, origin_y, pitch_x, pitch_y, z_min,
// z_max, u32 flags (1 = has NaN cells), u32 0; then rows * cols f32 (48-byte header).
std::string encode_grid(const GridData& grid);

// One polyline vertex: the end of a move from the previous vertex.
struct PathVertex {
  float x = 0, y = 0, z = 0;
  std::uint32_t line = 0;  // program.nc line of the move that ends here (0 = unknown)
  bool rapid = false;      // G0 (or G28) into this vertex; else cutting (G1, arcs)
  friend bool operator==(const PathVertex&, const PathVertex&) = default;
};

// Every move of every operation as vertices; arcs become chords within chord_tolerance_mm;
// dwells and pauses add nothing. The first vertex is the first move's end.
std::vector<PathVertex> toolpath_polyline(const cam::Toolpath& toolpath, double chord_tolerance_mm);

// Drops vertices that lie within tolerance_mm of the chord that replaces them, keeping every
// change between rapid and cutting; doubles the tolerance until at most max_vertices remain
// (then keeps every k-th vertex). The first and last vertices always stay.
std::vector<PathVertex> decimate_polyline(const std::vector<PathVertex>& path, double tolerance_mm,
                                          std::size_t max_vertices);

// "BTPH" u32 version=1, u32 count, u32 0; then count × {f32 x, y, z, u32 line | rapid << 31}.
std::string encode_toolpath(const std::vector<PathVertex>& path);

}  // namespace basso::server
