#pragma once
// GrayImage: a decoded picture as relief algorithms see it — one float channel in [0, 1]
// (luminance, Rec. 709 weights for colour input) and an optional mask from the alpha channel.
// Rows are in Heightfield orientation: row 0 is the BOTTOM row of the picture (loaders flip), so
// a relief made from it needs no further flip (see heightfield.h).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace basso {

struct GrayImage {
  int rows = 0;
  int cols = 0;
  std::vector<float> values;       // row-major, rows * cols, in [0, 1]
  std::vector<std::uint8_t> mask;  // empty, or rows * cols: 1 = opaque (part), 0 = transparent

  GrayImage() = default;
  GrayImage(int rows_, int cols_, float value = 0.0f)
      : rows(rows_),
        cols(cols_),
        values(static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_), value) {}
  std::size_t size() const { return values.size(); }
  std::size_t index(int r, int c) const {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) +
           static_cast<std::size_t>(c);
  }
  float& at(int r, int c) { return values[index(r, c)]; }
  float at(int r, int c) const { return values[index(r, c)]; }

  friend bool operator==(const GrayImage&, const GrayImage&) = default;
};

}  // namespace basso
