// Lambertian hillshade of a heightfield (see shaded_preview.h); PNG through write_png.
#include "basso/core/shaded_preview.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include "basso/core/png_file.h"

namespace basso {
namespace {

std::unexpected<Error> bad(const char* field, std::string message) {
  Error e{ErrorCode::invalid_argument, std::move(message)};
  e.field = field;
  return std::unexpected(e);
}

Result<void> check(const Heightfield& f, const ShadeOptions& o) {
  if (f.rows < 1 || f.cols < 1 || f.size() != static_cast<std::size_t>(f.rows) * f.cols)
    return bad("heightfield", "cannot shade an empty or inconsistent heightfield");
  if (f.has_mask() && f.mask.size() != f.size())
    return bad("mask", "size does not match the heightfield");
  if (!std::isfinite(f.pitch_mm) || f.pitch_mm <= 0) return bad("pitch_mm", "must be > 0");
  if (std::ranges::any_of(f.heights, [](float z) { return !std::isfinite(z); }))
    return bad("heights", "the heightfield holds a non-finite height");
  if (!std::isfinite(o.azimuth_deg)) return bad("azimuth_deg", "must be finite");
  if (!(o.elevation_deg > 0 && o.elevation_deg <= 90))
    return bad("elevation_deg", "must be in (0, 90] degrees");
  if (!(o.ambient >= 0 && o.ambient < 1)) return bad("ambient", "must be in [0, 1)");
  if (!(o.z_scale > 0 && o.z_scale <= 1000)) return bad("z_scale", "must be in (0, 1000]");
  if (!(o.background >= 0 && o.background <= 1)) return bad("background", "must be in [0, 1]");
  return {};
}

std::uint8_t to_byte(double intensity) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(intensity, 0.0, 1.0) * 255.0));
}

}  // namespace

Result<ShadedImage> shade_heightfield(const Heightfield& f, const ShadeOptions& o) {
  if (auto ok = check(f, o); !ok) return std::unexpected(ok.error());
  constexpr double deg = std::numbers::pi / 180.0;
  const double lx = std::cos(o.elevation_deg * deg) * std::sin(o.azimuth_deg * deg);
  const double ly = std::cos(o.elevation_deg * deg) * std::cos(o.azimuth_deg * deg);
  const double lz = std::sin(o.elevation_deg * deg);
  const std::uint8_t background = to_byte(o.background);

  ShadedImage out{f.rows, f.cols, std::vector<std::uint8_t>(f.size())};
  for (int r = 0; r < f.rows; ++r) {
    const int r0 = std::max(r - 1, 0), r1 = std::min(r + 1, f.rows - 1);
    std::uint8_t* dst = out.pixels.data() + static_cast<std::size_t>(f.rows - 1 - r) * f.cols;
    for (int c = 0; c < f.cols; ++c) {
      if (!f.inside(r, c)) {
        dst[c] = background;
        continue;
      }
      const int c0 = std::max(c - 1, 0), c1 = std::min(c + 1, f.cols - 1);
      const double dzdx =
          c1 > c0 ? (f.at(r, c1) - f.at(r, c0)) * o.z_scale / ((c1 - c0) * f.pitch_mm) : 0.0;
      const double dzdy =
          r1 > r0 ? (f.at(r1, c) - f.at(r0, c)) * o.z_scale / ((r1 - r0) * f.pitch_mm) : 0.0;
      const double lambert =
          std::max(0.0, (-dzdx * lx - dzdy * ly + lz) / std::sqrt(dzdx * dzdx + dzdy * dzdy + 1));
      dst[c] = to_byte(o.ambient + (1 - o.ambient) * lambert);
    }
  }
  return out;
}

Result<ShadedImage> write_shaded_preview(const Heightfield& f, const std::string& png_path,
                                         const ShadeOptions& o) {
  auto image = shade_heightfield(f, o);
  if (!image) {
    Error e = image.error();
    e.file = png_path;
    return std::unexpected(e);
  }
  const PngImage png{image->cols, image->rows, 1, 8, {image->pixels.begin(), image->pixels.end()}};
  if (auto ok = write_png(png, png_path); !ok) {
    Error e = ok.error();
    if (e.code == ErrorCode::io_error) e.message = "cannot write the preview PNG";
    return std::unexpected(e);
  }
  return image;
}

}  // namespace basso
