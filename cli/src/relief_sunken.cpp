#include "relief_sunken.h"

#include "basso/core/line_drawing.h"
#include "basso/core/sunken_relief.h"

namespace basso::cli {

Result<ReliefKind> relief_kind_from(const std::string& name) {
  if (name == "bas") return ReliefKind::bas;
  if (name == "sunken-lines") return ReliefKind::sunken_lines;
  if (name == "sunken") return ReliefKind::sunken;
  Error e{ErrorCode::invalid_argument,
          "'" + name + "' is not a relief kind (bas, sunken-lines or sunken)"};
  e.field = "--kind";
  return std::unexpected(e);
}

Result<Heightfield> make_sunken(ReliefKind kind, const GrayImage& samples,
                                const BasReliefOptions& o) {
  if (kind == ReliefKind::sunken_lines) {
    auto lines = line_drawing(samples);
    if (!lines) return std::unexpected(lines.error());
    return engraved_line_relief(*lines, o.depth_mm, o.pitch_mm);
  }
  if (o.mode != ReliefMode::depth) {
    Error e{ErrorCode::invalid_argument, "--kind sunken needs a depth map: add --mode depth"};
    e.field = "--kind";
    return std::unexpected(e);
  }
  // The depth map: white (or black with --invert) is nearest; z in mm at the relief's depth.
  Heightfield depth(samples.rows, samples.cols, o.pitch_mm, 0.0f);
  depth.mask = samples.mask;
  for (std::size_t i = 0; i < depth.size(); ++i)
    depth.heights[i] =
        static_cast<float>(o.depth_mm * (o.invert ? 1.0 - samples.values[i] : samples.values[i]));
  LineDrawingOptions lo;
  lo.detector = LineDetector::canny;
  auto lines = line_drawing(samples, lo);
  if (!lines) return std::unexpected(lines.error());
  SunkenReliefOptions so;
  so.depth_mm = o.depth_mm;
  so.threads = o.threads;
  so.cancel = o.cancel;
  auto relief = smooth_sunken_relief(depth, *lines, so);
  if (!relief) return std::unexpected(relief.error());
  return std::move(relief->relief);
}

}  // namespace basso::cli
