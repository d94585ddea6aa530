#include <chrono>

#include "basso/cam/relief_tool.h"
#include "basso/core/image_io.h"
#include "basso/core/relief_from_picture.h"
#include "basso/pipeline/stages.h"

namespace basso::pipeline {

Result<ReliefStage> relief_stage(const ReliefInput& input, const StageControl& control) {
  using clock = std::chrono::steady_clock;
  auto last = clock::now();
  auto lap = [&] {
    const auto now = clock::now();
    const double s = std::chrono::duration<double>(now - last).count();
    last = now;
    return s;
  };
  ReliefStage out;
  auto picture =
      load_gray_image(input.picture, ImageLoadOptions{.max_megapixels = input.max_megapixels});
  if (!picture) return std::unexpected(picture.error());
  out.picture_rows = picture->rows;
  out.picture_cols = picture->cols;
  GridRequest grid = input.spec.grid;
  grid.max_megasamples = input.max_megapixels;
  BasReliefOptions options = input.spec.options;
  if (input.kind == InputKind::heightmap) options.mode = ReliefMode::depth;
  options.cancel = control.cancel;
  if (input.spec.tool_aware && options.tool_radius_mm == 0 && input.job) {
    if (const cam::OperationSpec* finish = cam::finishing_operation(*input.job)) {
      options.tool_radius_mm = cam::ball_tip_radius_mm(finish->tool).value_or(0.0);
      out.finishing_tool = finish->tool.name;
    }
  }
  out.tool_radius_mm = options.tool_radius_mm;
  if (control.progress) control.progress(0.0, "relief");
  auto relief = relief_from_picture(*picture, grid, std::move(options), [&](std::string_view step) {
    if (step == "resampled") out.decode_s = lap();
  });
  if (!relief) return std::unexpected(relief.error());
  out.relief_s = lap();
  out.relief = std::move(*relief);
  if (control.progress) control.progress(1.0, "relief");
  return out;
}

}  // namespace basso::pipeline
