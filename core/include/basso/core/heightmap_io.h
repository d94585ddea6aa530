#pragma once
// Heightmap files: a Heightfield as a 16-bit PNG plus a sidecar JSON with its physical scale, and
// plain 8/16-bit depth pictures read as heightfields with a user-given depth.
//
// File convention (docs/architecture.md, "Heightmap files"):
//  - `<name>.png`: 16-bit; the PNG's top row is the field's highest row (it reads the right way
//    up). Sample v in 0..65535 encodes z = z_min_mm + v / 65535 * (z_max_mm - z_min_mm), with
//    z_min/z_max the range of ALL samples (background included). Without a mask the PNG is
//    16-bit gray; with a mask it is 16-bit RGBA with R = G = B = v and alpha 65535 (part) or 0
//    (background), so viewers show the background transparent.
//  - `<name>.json` (same path, extension replaced): {"format": "basso-heightmap", "version": 1,
//    "rows", "cols", "pitch_mm", "origin_x_mm", "origin_y_mm", "z_min_mm", "z_max_mm",
//    "mask": true|false}.
//  - Loading gives every sample within one 16-bit step ((z_max - z_min) / 65535) of the saved
//    field; saving a loaded field again writes the identical PNG and sidecar.

#include <string>

#include "basso/base/error.h"
#include "basso/core/heightfield.h"
#include "basso/core/image_io.h"

namespace basso {

// `<path without extension>.json`.
std::string heightmap_sidecar_path(const std::string& png_path);

// Writes `png_path` and its sidecar. Errors: invalid_argument (empty field, non-finite heights,
// pitch <= 0, mask of the wrong size), io_error (cannot write; names the file).
Result<void> save_heightmap(const Heightfield& field, const std::string& png_path);

// Reads a heightmap written by save_heightmap (or any 8/16-bit gray PNG with such a sidecar;
// 8-bit samples encode v / 255). Errors name the PNG or the sidecar: file_not_found (either
// missing), parse_error (sidecar JSON, with line/column), invalid_spec (a sidecar field missing or
// out of range, field named), bad_format (PNG size differs from the sidecar's rows/cols).
Result<Heightfield> load_heightmap(const std::string& png_path,
                                   const ImageLoadOptions& image_options = {});

struct DepthImageOptions {
  double depth_mm = 5.0;  // z range of the result: white → 0 (stock top), black → -depth_mm. > 0
  double pitch_mm = 0.1;   // distance between samples (one per pixel), mm. Default 0.1, > 0
  bool invert = false;     // true: black → 0 and white → -depth_mm (dark is high)
  ImageLoadOptions image;  // size limits for the picture
};

// Reads any picture load_gray_image takes (8/16-bit, gray or colour → luminance, alpha → mask)
// as a depth map: z = (v - 1) * depth_mm, or -v * depth_mm with invert, v in [0, 1]; background
// samples (mask 0) sit at the base level -depth_mm, as in make_bas_relief. Origin (0, 0). Errors as
// load_gray_image, invalid_argument for options (field named).
Result<Heightfield> load_depth_image(const std::string& path,
                                     const DepthImageOptions& options = {});

}  // namespace basso
