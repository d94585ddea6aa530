#pragma once
// Where the stock and the relief sit, in one place: plan_job cuts in these coordinates and the
// dry run carves a stock placed by the same numbers, so the two cannot disagree.
//
// Stock coordinates: the stock's lower-left corner at x = y = 0, its top at z = 0. Work
// (program) coordinates: stock coordinates + (work_dx_mm, work_dy_mm, work_dz_mm), from the job's
// origin options (docs/job-spec.md, "origin").

#include "basso/cam/job_spec.h"
#include "basso/core/heightfield.h"

namespace basso::cam {

struct Placement {
  double stock_width_mm = 0.0;   // the spec's, or the relief's footprint plus its offset, mm
  double stock_height_mm = 0.0;  // likewise in y, mm
  double relief_x_mm = 0.0;      // relief's lower-left corner in stock coordinates, mm
  double relief_y_mm = 0.0;
  double relief_top_offset_mm = 0.0;  // the relief's zero level below the stock top, mm (>= 0)
  double work_dx_mm = 0.0;            // stock → work: -width/2 for origin xy "center", else 0
  double work_dy_mm = 0.0;            // -height/2 for "center", else 0
  double work_dz_mm = 0.0;            // the stock thickness for origin z "table", else 0
};

// The placement `job` gives `relief` (whose own origin is ignored).
Placement place(const JobSpec& job, const Heightfield& relief);

// `relief` as the part it should become, in work coordinates: its origin at the placed corner
// shifted to work X/Y, its heights lowered by relief_top_offset_mm (Z as the stock-top origin
// reads them; the dry run's stock carries work_dz_mm as its top).
Heightfield placed_relief(const Placement& placement, const Heightfield& relief);

}  // namespace basso::cam
