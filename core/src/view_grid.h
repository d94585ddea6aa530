#pragma once
// Private to core: the one grid rule of the mesh relief (mesh_relief.cpp) and the mesh line
// drawing (mesh_lines.cpp), so that a model's relief and its drawing from one view share their
// samples. The fitted side (width_mm along u or, when width_mm is 0, height_mm along v) is exactly
// size_mm with round(size_mm / pitch_mm) + 1 samples (the grid rule of resample.h), the other side
// round(extent / grid pitch) + 1 samples; then margin_px samples on every side.
#include "basso/base/error.h"
#include "basso/core/zbuffer.h"

namespace basso {

struct ViewGridRequest {
  double width_mm = 0;  // fitted width, mm; 0 = fit height_mm instead (callers validate: one > 0)
  double height_mm = 0;
  double pitch_mm = 0.1;          // wanted sample spacing, mm (> 0), adjusted to fit exactly
  double max_megasamples = 64.0;  // largest grid accepted, margins included, millions of samples
  int margin_px = 0;              // samples added on every side (>= 0)
  const char* what = "relief";    // what the grid is for, named in the too_large message
};

struct ViewGrid {
  DepthGrid grid;          // the samples in the view plane, model units
  double pitch_mm = 0;     // the adjusted pitch, mm
  double mm_per_unit = 0;  // fit scale
};

// Errors: bad_format "the view sees nothing" for an extent without area (a flat model seen edge
// on, or a line along the view); too_large over max_megasamples or 10⁶ samples a side.
Result<ViewGrid> fit_view_grid(const ViewExtent& extent, const ViewGridRequest& request);

}  // namespace basso
