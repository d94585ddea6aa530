// Line drawing outputs (line_drawing.h): the PNG of the line image and the SVG of the outlines.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "basso/core/line_drawing.h"
#include "basso/core/png_file.h"

namespace basso {

Result<void> save_line_image(const GrayImage& lines, const std::string& png_path) {
  if (lines.rows < 1 || lines.cols < 1 || lines.values.size() != lines.size())
    return fail(ErrorCode::invalid_argument, "cannot save an empty line image", png_path);
  PngImage img{
      .width = lines.cols, .height = lines.rows, .channels = 1, .bit_depth = 8, .samples = {}};
  img.samples.resize(lines.size());
  for (int r = 0; r < lines.rows; ++r)  // row 0 of the image is the picture's bottom
    for (int c = 0; c < lines.cols; ++c)
      img.samples[static_cast<std::size_t>(lines.rows - 1 - r) * lines.cols + c] =
          static_cast<std::uint16_t>(
              std::lround(255.0 * (1.0 - std::clamp(lines.at(r, c), 0.0f, 1.0f))));
  if (auto ok = write_png(img, png_path); !ok) return ok;
  return {};
}

std::string stroke_outlines_svg(const std::vector<std::vector<PixelPoint>>& outlines, int rows,
                                int cols, double pitch_mm) {
  char buf[160];
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  const double w = (cols - 1) * pitch_mm, h = (rows - 1) * pitch_mm;
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.3fmm\" height=\"%.3fmm\" "
                "viewBox=\"0 0 %.3f %.3f\">\n",
                w, h, w, h);
  out += buf;
  out += "  <path fill=\"black\" fill-rule=\"evenodd\" d=\"";
  for (const auto& loop : outlines) {
    for (std::size_t i = 0; i < loop.size(); ++i) {
      // Picture orientation: pixel row y (0 = bottom) is SVG y = (rows - 1 - y) · pitch.
      std::snprintf(buf, sizeof buf, "%s%.4f %.4f ", i == 0 ? "M" : "L", loop[i].x * pitch_mm,
                    (rows - 1 - loop[i].y) * pitch_mm);
      out += buf;
    }
    out += "Z ";
  }
  out += "\"/>\n</svg>\n";
  return out;
}

}  // namespace basso
