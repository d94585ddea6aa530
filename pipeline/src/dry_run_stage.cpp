#include <cstdio>

#include "basso/cam/placement.h"
#include "basso/pipeline/stages.h"

namespace basso::pipeline {

std::string mm_text(double mm) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", mm);
  std::string t = text;
  while (t.back() == '0') t.pop_back();
  if (t.back() == '.') t.pop_back();
  return t;
}

Result<DryRunStage> dry_run_stage(const Heightfield& relief, const cam::JobSpec& job,
                                  const cam::Toolpath& toolpath, const StageControl& control) {
  if (toolpath.operations.empty())
    return fail(ErrorCode::impossible_job, "the toolpath has no operations");
  DryRunStage out;
  const cam::Placement placed = cam::place(job, relief);
  out.target = cam::placed_relief(placed, relief);
  cam::DryRunOptions& o = out.options;
  o.stock.size_x_mm = placed.stock_width_mm;
  o.stock.size_y_mm = placed.stock_height_mm;
  o.stock.thickness_mm =
      job.stock_thickness_mm > 0 ? job.stock_thickness_mm : -height_range(out.target).min + 5.0;
  o.stock.origin_x_mm = placed.work_dx_mm;
  o.stock.origin_y_mm = placed.work_dy_mm;
  o.stock.top_z_mm = placed.work_dz_mm;
  // The tool starts at work X/Y zero on the stock top, not at work Z 0: with origin z "table"
  // that is the table, and the first move would carve a line through the stock from there.
  o.start = {0.0, 0.0, placed.work_dz_mm};
  o.use_target_grid = true;
  o.cancel = control.cancel;  // polled every few thousand segments per band
  if (control.progress) control.progress(0.0, "dry run");
  auto report = cam::dry_run(toolpath, o, &out.target);
  if (!report) return std::unexpected(report.error());
  out.report = std::move(*report);
  const auto& r = out.report;
  if (r.rapid_into_material_count > 0)
    out.warnings.push_back(std::to_string(r.rapid_into_material_count) +
                           " rapid moves touch material");
  if (r.deep_plunge_count > 0)
    out.warnings.push_back(std::to_string(r.deep_plunge_count) + " feed plunges deeper than " +
                           mm_text(o.plunge_limit_mm) + " mm");
  if (r.target && r.target->max_gouge_mm > o.tolerance_mm)
    out.warnings.push_back("the dry run gouges the relief by up to " +
                           mm_text(r.target->max_gouge_mm) + " mm");
  if (control.progress) control.progress(1.0, "dry run");
  return out;
}

}  // namespace basso::pipeline
