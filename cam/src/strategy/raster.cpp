#include "basso/cam/strategy/raster.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "basso/cam/strategy/linking.h"
#include "basso/cam/strategy/path_simplify.h"
#include "strategy/raster_passes.h"

namespace basso::cam {

std::string_view to_string(RasterAxis axis) {
  switch (axis) {
    case RasterAxis::x:
      return "raster-x";
    case RasterAxis::y:
      return "raster-y";
    case RasterAxis::xy:
      return "raster-xy";
  }
  return "raster-x";
}

double stepover_for_scallop_mm(const Tool& tool, double h) {
  const auto chord = [h](double r) { return 2.0 * std::sqrt(std::max(0.0, 2.0 * r * h - h * h)); };
  const double D = tool.diameter_mm;
  double s = D;
  switch (tool.kind) {
    case ToolKind::flat:
      s = D;
      break;
    case ToolKind::ball:
      s = chord(tool.radius_mm());
      break;
    case ToolKind::bull:
      s = chord(tool.corner_radius_mm) + D - 2.0 * tool.corner_radius_mm;
      break;
    case ToolKind::vbit:
      s = 2.0 * h * std::tan(tool.included_angle_deg * std::numbers::pi / 360.0) +
          tool.tip_diameter_mm;
      break;
    case ToolKind::tapered_ball:
      s = chord(tool.tip_diameter_mm / 2.0);
      break;
  }
  return std::min(s, D);
}

double resolved_stepover_mm(const Tool& tool, const RasterOptions& options) {
  if (options.stepover_mm > 0) return options.stepover_mm;
  if (options.scallop_height_mm > 0)
    return stepover_for_scallop_mm(tool, options.scallop_height_mm);
  return tool.default_stepover_mm();
}

namespace {

Result<void> check_options(const Heightfield& field, const RasterOptions& o) {
  auto bad = [](std::string what) { return fail(ErrorCode::invalid_argument, std::move(what)); };
  if (field.rows < 1 || field.cols < 1) return bad("raster of an empty heightfield");
  if (!std::isfinite(o.stepover_mm) || o.stepover_mm < 0) return bad("stepover_mm must be >= 0");
  if (!std::isfinite(o.scallop_height_mm) || o.scallop_height_mm < 0)
    return bad("scallop_height_mm must be >= 0");
  if (!std::isfinite(o.tolerance_mm) || o.tolerance_mm < 0) return bad("tolerance_mm must be >= 0");
  if (!std::isfinite(o.safe_z_mm) || o.safe_z_mm <= 0) return bad("safe_z_mm must be > 0");
  if (!std::isfinite(o.max_stay_down_mm) || o.max_stay_down_mm < 0)
    return bad("max_stay_down_mm must be >= 0");
  if (!std::isfinite(o.arc_chord_allowance_mm) || o.arc_chord_allowance_mm < 0)
    return bad("arc_chord_allowance_mm must be >= 0");
  if (o.arc_min_segments < 2) return bad("arc_min_segments must be >= 2");
  if (!std::isfinite(o.corner_split_rad) || o.corner_split_rad < 0 ||
      o.corner_split_rad >= std::numbers::pi)
    return bad("corner_split_rad must be >= 0 and < pi");
  return {};
}

}  // namespace

Result<Operation> raster_finish(const Heightfield& field, const Tool& tool,
                                const RasterOptions& options) {
  if (auto ok = check_options(field, options); !ok) return std::unexpected(ok.error());
  if (auto valid = validate(tool); !valid) return std::unexpected(valid.error());
  const double stepover = resolved_stepover_mm(tool, options);
  if (!(stepover > 0)) return fail(ErrorCode::invalid_argument, "stepover must be > 0");
  const int step = std::max(1, static_cast<int>(std::floor(stepover / field.pitch_mm + 1e-9)));

  ClMapOptions cl;
  cl.border = options.border;
  cl.stock_to_leave_mm = options.stock_to_leave_mm;
  cl.cancel = options.cancel;
  detail::PassGroupOptions pass{.step_samples = step,
                                .tolerance_mm = options.tolerance_mm,
                                .cut = options.cut,
                                .threads = options.threads,
                                .progress = options.progress,
                                .limit_to_mask = options.boundary == MachiningBoundary::relief,
                                .arcs = options.arcs,
                                .arc_chord_allowance_mm = options.arc_chord_allowance_mm,
                                .arc_min_segments = options.arc_min_segments,
                                .corner_split_rad = options.corner_split_rad};
  const bool do_x = options.axis != RasterAxis::y;
  const bool do_y = options.axis != RasterAxis::x;
  pass.progress_scale = do_x && do_y ? 0.5 : 1.0;

  LinkOptions link{.safe_z_mm = options.safe_z_mm,
                   .max_stay_down_mm = options.max_stay_down_mm > 0 ? options.max_stay_down_mm
                                                                    : 2.0 * step * field.pitch_mm,
                   .feed_mm_per_min = tool.feed_mm_per_min,
                   .plunge_mm_per_min = tool.plunge_mm_per_min,
                   .check_threads = options.threads};  // the GougeChecker is const
  std::vector<Move> moves;
  Point3 at{field.origin_x_mm, field.origin_y_mm, options.safe_z_mm};
  for (int axis = 0; axis < 2; ++axis) {
    if ((axis == 0 && !do_x) || (axis == 1 && !do_y)) continue;
    pass.along_y = axis == 1;
    pass.progress_offset = axis == 1 && do_x ? 0.5 : 0.0;
    auto group = detail::raster_pass_group(field, tool, cl, pass);
    if (!group) return std::unexpected(group.error());
    order_sections(group->sections, at);
    auto linked = link_sections(group->sections, link, group->link_check);
    if (moves.empty())
      moves = std::move(linked);
    else
      moves.insert(moves.end(), linked.begin(), linked.end());
    if (!moves.empty()) at = moves.back().end;
  }
  Operation op;
  op.name = "finish " + std::string(to_string(options.axis));
  op.tool = tool;
  op.spindle_rpm = tool.spindle_rpm;
  op.moves = std::move(moves);
  return op;
}

}  // namespace basso::cam
