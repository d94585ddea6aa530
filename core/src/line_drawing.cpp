// Line drawings from a picture (line_drawing.h): the checks and stroke measures here, XDoG or
// Canny, the §5.3.3 clean-up and the outlines in the OpenCV module (opencv_kernels.h).
#include "basso/core/line_drawing.h"

#include <cmath>

#include "opencv_kernels.h"

namespace basso {
namespace {

std::unexpected<Error> bad(const char* field, std::string message) {
  Error e{ErrorCode::invalid_argument, std::string(field) + " " + std::move(message)};
  e.field = field;
  return std::unexpected(e);
}

}  // namespace

Result<void> validate(const LineDrawingOptions& o) {
  if (!(o.sigma_px > 0 && o.sigma_px <= 50)) return bad("sigma_px", "must be in (0, 50] pixels");
  if (!(o.k > 1 && o.k <= 10)) return bad("k", "must be in (1, 10]");
  if (!(o.tau > 0 && o.tau <= 1)) return bad("tau", "must be in (0, 1]");
  if (!(o.epsilon >= -1 && o.epsilon <= 1)) return bad("epsilon", "must be in [-1, 1]");
  if (!(o.phi > 0 && std::isfinite(o.phi))) return bad("phi", "must be > 0");
  if (!(o.canny_low > 0 && o.canny_low < 1)) return bad("canny_low", "must be in (0, 1)");
  if (!(o.canny_high > o.canny_low && o.canny_high < 1))
    return bad("canny_high", "must be > canny_low and < 1");
  if (o.stroke_width_px < 1 || o.stroke_width_px > 64)
    return bad("stroke_width_px", "must be in [1, 64]");
  if (o.open_passes < 0 || o.open_passes > 16) return bad("open_passes", "must be in [0, 16]");
  if (o.erode_px < 1 || o.erode_px % 2 == 0 || o.erode_px > 63)
    return bad("erode_px", "must be odd, 1 to 63");
  if (o.dilate_px < 1 || o.dilate_px % 2 == 0 || o.dilate_px > 63)
    return bad("dilate_px", "must be odd, 1 to 63");
  if (o.min_area_px < 0) return bad("min_area_px", "must be >= 0");
  if (!(o.antialias_sigma_px >= 0 && o.antialias_sigma_px <= 10))
    return bad("antialias_sigma_px", "must be in [0, 10]");
  return {};
}

Result<GrayImage> line_drawing(const GrayImage& picture, const LineDrawingOptions& o) {
  if (auto ok = validate(o); !ok) return std::unexpected(ok.error());
  if (picture.rows < 1 || picture.cols < 1 || picture.values.size() != picture.size())
    return fail(ErrorCode::invalid_argument, "line drawing of an empty picture");
  auto kernels = detail::opencv_kernels();
  if (!kernels) return std::unexpected(kernels.error());
  return (*kernels)->line_drawing(picture, o);
}

double stroke_fraction(const GrayImage& lines) {
  if (lines.values.empty()) return 0.0;
  std::size_t n = 0;
  for (float v : lines.values) n += v >= 0.5f;
  return static_cast<double>(n) / static_cast<double>(lines.values.size());
}

Result<std::vector<std::vector<PixelPoint>>> stroke_outlines(const GrayImage& lines,
                                                             double tolerance_px) {
  auto kernels = detail::opencv_kernels();
  if (!kernels) return std::unexpected(kernels.error());
  return (*kernels)->stroke_outlines(lines, tolerance_px);
}

}  // namespace basso
