#pragma once
// Heightfield: the value type every stage of basso passes along — relief algorithms produce it,
// CAM reads it, the dry-run simulator carves one (the stock Z-map).
//
// Conventions (docs/architecture.md):
//  - Sample (row r, col c) sits at x = origin_x_mm + c * pitch_mm, y = origin_y_mm + r * pitch_mm.
//    Row 0 is the lowest Y (machine convention, Y up); image loaders flip so a picture's top
//    row ends up at the highest Y and the relief reads the right way up on the machine.
//  - Heights are in mm with 0 at the stock top and negative values into the material: a relief of
//    depth d spans z in [-d, 0].
//  - mask is empty (every sample belongs to the part) or rows*cols bytes, 1 = part of the relief,
//    0 = background (flat ground: relief algorithms put it at the base level, -depth).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace basso {

struct Heightfield {
  int rows = 0;
  int cols = 0;
  double pitch_mm = 0.1;           // distance between neighbouring samples, mm (> 0)
  double origin_x_mm = 0.0;        // x of column 0, mm
  double origin_y_mm = 0.0;        // y of row 0, mm
  std::vector<float> heights;      // row-major, rows * cols, mm
  std::vector<std::uint8_t> mask;  // empty, or rows * cols: 1 = part, 0 = background

  Heightfield() = default;
  // A field of the given size filled with `value` mm, without mask.
  Heightfield(int rows_, int cols_, double pitch_mm_, float value = 0.0f)
      : rows(rows_),
        cols(cols_),
        pitch_mm(pitch_mm_),
        heights(static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_), value) {}

  std::size_t size() const { return heights.size(); }
  bool empty() const { return heights.empty(); }
  bool has_mask() const { return !mask.empty(); }
  std::size_t index(int r, int c) const {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(c);
  }
  float& at(int r, int c) { return heights[index(r, c)]; }
  float at(int r, int c) const { return heights[index(r, c)]; }
  // True when the sample belongs to the part (always true without a mask).
  bool inside(int r, int c) const { return mask.empty() || mask[index(r, c)] != 0; }

  double width_mm() const { return cols > 1 ? (cols - 1) * pitch_mm : 0.0; }   // x extent
  double height_mm() const { return rows > 1 ? (rows - 1) * pitch_mm : 0.0; }  // y extent
  double x_mm(int c) const { return origin_x_mm + c * pitch_mm; }
  double y_mm(int r) const { return origin_y_mm + r * pitch_mm; }

  friend bool operator==(const Heightfield&, const Heightfield&) = default;
};

// Smallest and largest height (over masked-in samples when a mask exists). {0,0} when empty.
struct HeightRange {
  float min = 0.0f;
  float max = 0.0f;
};
HeightRange height_range(const Heightfield& field);

}  // namespace basso
