#pragma once
// Shaded preview: the picture a user looks at before carving — the heightfield lit by one
// distant light with Lambert's cosine law, I = ambient + (1 − ambient) · max(0, n · l).
//
// Normals come from central differences with the pitch (one-sided at the borders):
// n ∝ (−∂z/∂x, −∂z/∂y, 1), ∂z/∂x = (z(c+1) − z(c−1)) / (2 · pitch). The light direction follows
// the hillshade convention: azimuth clockwise from +y ("north", the picture's top) and elevation
// above the horizon; the default 315° / 45° lights from the upper left.

#include <cstdint>
#include <string>
#include <vector>

#include "basso/base/error.h"
#include "basso/core/heightfield.h"

namespace basso {

struct ShadeOptions {
  double azimuth_deg = 315.0;   // light direction, degrees clockwise from +y. Default 315 (upper
                                // left), any finite value
  double elevation_deg = 45.0;  // light height above the horizon, degrees. Default 45, (0, 90]
  double ambient = 0.0;         // light reaching every sample, fraction. Default 0, range [0, 1)
  double z_scale = 1.0;     // exaggeration of heights before shading. Default 1, range (0, 1000]
  double background = 0.5;  // intensity of masked-out samples: a flat neutral grey. [0, 1]
};

// 8-bit shading in picture orientation: row 0 is the TOP of the picture (the field's highest
// row), values 0..255.
struct ShadedImage {
  int rows = 0;
  int cols = 0;
  std::vector<std::uint8_t> pixels;  // row-major, rows * cols
  std::uint8_t at(int r, int c) const { return pixels[static_cast<std::size_t>(r) * cols + c]; }
};

// Errors: invalid_argument for an empty field, pitch <= 0, non-finite heights or options out of
// range (field named).
Result<ShadedImage> shade_heightfield(const Heightfield& field, const ShadeOptions& options = {});

// shade_heightfield written as an 8-bit gray PNG. Errors as above plus io_error naming the file.
Result<ShadedImage> write_shaded_preview(const Heightfield& field, const std::string& png_path,
                                         const ShadeOptions& options = {});

}  // namespace basso
