#pragma once
// What a dry run hands to people: the error-map picture (with a legend), the carved-stock preview
// and the JSON report.
//
// Error map colours: carved - target within +-tolerance is green ("on target"); below the target
// (a gouge) shades from orange to red at -scale; above it (stock left) from light to deep blue
// at +scale. A legend strip under the map shows the scale with its numbers in mm. The picture is
// the right way up (row 0 = highest Y).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "basso/base/error.h"
#include "basso/cam/simulate/dry_run.h"
#include "basso/core/heightfield.h"

namespace basso::cam {

struct RgbImage {
  int rows = 0, cols = 0;
  std::vector<std::uint8_t> pixels;  // row-major RGB, rows * cols * 3
  std::uint8_t* at(int r, int c) { return &pixels[(static_cast<std::size_t>(r) * cols + c) * 3]; }
};

// The colour of one difference (carved - target, mm).
std::array<std::uint8_t, 3> error_colour(double diff_mm, double tolerance_mm, double scale_mm);

// Map of carved vs target (target sampled bilinearly at the carved grid) plus a legend strip.
// scale_mm <= 0 picks max(4 * tolerance, the largest |difference|).
Result<RgbImage> error_map_image(const Heightfield& carved, const Heightfield& target,
                                 double tolerance_mm, double scale_mm = 0.0);

// An 8-bit RGB PNG, deflated by core's write_png (basso/core/png_file.h). io_error names the file.
Result<void> write_png(const RgbImage& image, const std::string& path);

// Shaded preview of the carved stock (core's write_shaded_preview) as a PNG.
Result<void> write_carved_preview(const Heightfield& stock, const std::string& path);

// The report as JSON: stock, volume, moves, times, target comparison, warnings with lines.
std::string dry_run_report_json(const DryRunReport& report);

}  // namespace basso::cam
