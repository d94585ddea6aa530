#pragma once
// Line drawings from a picture (Wang 2011, thesis §5.3): an edge/line detector, the clean-up of
// §5.3.3, and a vector form of the strokes. The line image L is in [0, 1], 1 = on a stroke (ink),
// anti-aliased at the stroke edges; it feeds the engraved-line sunken relief (sunken_relief.h,
// z = −d·L) and the line term of the smooth sunken relief, and its stroke outlines V-carve.
//
// Detectors:
//  - XDoG (Winnemöller, Kyprianidis & Olsen 2012, "XDoG: an eXtended difference-of-Gaussians
//    compendium", eq. 5/7 in its thresholding form): D = G_σ ∗ I − τ·G_kσ ∗ I, ink where D < ε,
//    soft edge −tanh(φ (D − ε)). Good for line art and portraits.
//  - Canny (1986) with hysteresis (OpenCV), on the picture blurred by σ; thresholds are fractions
//    of the largest Sobel gradient magnitude 4·√2 (a 0 → 1 step), so they do not depend on the
//    picture's range.
// Clean-up (§5.3.3), in order: strokes widened to at least stroke_width_px (dilation by a disc),
// `open_passes` × (erosion by erode_px × erode_px, then dilation by dilate_px × dilate_px), removal
// of connected components smaller than min_area_px, and anti-aliasing by a Gaussian of
// antialias_sigma_px (0 = binary).

#include <string>
#include <vector>

#include "basso/base/error.h"
#include "basso/core/gray_image.h"

namespace basso {

enum class LineDetector { xdog, canny };

struct LineDrawingOptions {
  LineDetector detector = LineDetector::xdog;
  double sigma_px = 1.0;    // XDoG: inner Gaussian σ; Canny: pre-blur σ, pixels (> 0, <= 50)
  double k = 1.6;           // XDoG: outer/inner σ ratio (> 1)
  double tau = 0.98;        // XDoG: weight of the outer Gaussian, (0, 1]
  double epsilon = -0.01;   // XDoG: ink threshold on D (in picture units, [-1, 1])
  double phi = 100.0;       // XDoG: steepness of the soft edge (> 0)
  double canny_low = 0.08;  // Canny: hysteresis low threshold, fraction of the max gradient, (0, 1)
  double canny_high = 0.2;  // Canny: high threshold, > low, < 1
  int stroke_width_px = 3;  // strokes rendered at least this wide, pixels (>= 1; 1 = as found)
  int open_passes = 1;      // repetitions of erosion then dilation (>= 0; 0 = none)
  int erode_px = 3;         // erosion square side, pixels (>= 1, odd)
  int dilate_px = 5;        // dilation square side, pixels (>= 1, odd)
  int min_area_px = 30;     // components with fewer pixels are removed (>= 0)
  double antialias_sigma_px = 0.7;  // Gaussian σ for anti-aliased edges, pixels (>= 0; 0 = binary)
};

// Checks every option; the error names the field ("canny_high").
Result<void> validate(const LineDrawingOptions& options);

// The cleaned line image of a picture (same size; the picture's mask is kept and strokes outside
// it are dropped). Errors: invalid_argument for bad options or an empty picture; unsupported
// when basso's OpenCV module (libbasso_opencv.so, loaded on first use) cannot be loaded.
Result<GrayImage> line_drawing(const GrayImage& picture, const LineDrawingOptions& options = {});

// Fraction of pixels on a stroke (L >= 0.5).
double stroke_fraction(const GrayImage& lines);

struct PixelPoint {
  double x = 0.0, y = 0.0;  // x = column, y = row (row 0 = the picture's bottom), pixels
  friend bool operator==(const PixelPoint&, const PixelPoint&) = default;
};

// The strokes' outlines as closed polylines (first point not repeated): the boundaries of the
// regions where L >= 0.5 — outer boundaries and holes — simplified by Douglas–Peucker within
// tolerance_px. Closed by construction, so they V-carve directly. Empty when there is no stroke.
// Error: unsupported when basso's OpenCV module cannot be loaded (as line_drawing).
Result<std::vector<std::vector<PixelPoint>>> stroke_outlines(const GrayImage& lines,
                                                             double tolerance_px = 0.5);

}  // namespace basso

namespace basso {

// Writes the line image as an 8-bit gray PNG in picture orientation (ink black on white:
// 255·(1 − L)). Errors: io_error naming the file, invalid_argument for an empty image.
Result<void> save_line_image(const GrayImage& lines, const std::string& png_path);

// The stroke outlines as an SVG document in mm (pitch_mm per pixel, picture orientation: y down
// as SVG wants it), one <path> of closed subpaths with fill-rule evenodd — readable back by
// cam's SVG outline reader for V-carving.
std::string stroke_outlines_svg(const std::vector<std::vector<PixelPoint>>& outlines, int rows,
                                int cols, double pitch_mm);

}  // namespace basso
