#include "basso/cam/placement.h"

namespace basso::cam {

Placement place(const JobSpec& job, const Heightfield& relief) {
  Placement p;
  p.stock_width_mm =
      job.stock_width_mm > 0 ? job.stock_width_mm : job.relief_x_mm + relief.width_mm();
  p.stock_height_mm =
      job.stock_height_mm > 0 ? job.stock_height_mm : job.relief_y_mm + relief.height_mm();
  p.relief_x_mm = job.relief_x_mm;
  p.relief_y_mm = job.relief_y_mm;
  p.relief_top_offset_mm = job.relief_top_offset_mm;
  p.work_dx_mm = job.xy_origin == XyOrigin::center ? -p.stock_width_mm / 2 : 0.0;
  p.work_dy_mm = job.xy_origin == XyOrigin::center ? -p.stock_height_mm / 2 : 0.0;
  p.work_dz_mm = job.z_origin == ZOrigin::table ? job.stock_thickness_mm : 0.0;
  return p;
}

Heightfield placed_relief(const Placement& placement, const Heightfield& relief) {
  Heightfield out = relief;
  out.origin_x_mm = placement.relief_x_mm + placement.work_dx_mm;
  out.origin_y_mm = placement.relief_y_mm + placement.work_dy_mm;
  for (float& z : out.heights) z -= static_cast<float>(placement.relief_top_offset_mm);
  return out;
}

}  // namespace basso::cam
