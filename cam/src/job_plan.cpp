// plan_job: a validated JobSpec on a relief → the Toolpath in work coordinates.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "basso/cam/job_spec.h"
#include "basso/cam/placement.h"
#include "basso/cam/strategy/raster.h"
#include "basso/cam/strategy/roughing.h"
#include "basso/cam/strategy/vcarve.h"
#include "basso/cam/strategy/waterline.h"
#include "spec_problems.h"

namespace basso::cam {
namespace {

using detail::add_problem;
using detail::mm;

struct Stock {
  double width, height;
};

Stock stock_of(const JobSpec& job, const Heightfield& relief) {
  const Placement placed = place(job, relief);
  return {placed.stock_width_mm, placed.stock_height_mm};
}

BorderMode border_of(const JobSpec& job, const Heightfield& relief) {
  if (job.border) return *job.border;
  const Stock s = stock_of(job, relief);
  const double slack = relief.pitch_mm / 2;
  const bool covers = job.relief_x_mm <= slack && job.relief_y_mm <= slack &&
                      relief.width_mm() >= s.width - slack &&
                      relief.height_mm() >= s.height - slack;
  return covers ? BorderMode::open_air : BorderMode::stock_top;
}

// The vcarve operations: the spec's outline placed at the relief's corner, or the mask's edge.
Result<std::vector<Operation>> plan_vcarve(const Heightfield& relief, const OperationSpec& s,
                                           const JobSpec& job, double tolerance) {
  Outline outline;
  if (s.outline) {
    outline = *s.outline;
    double lo_x = 1e300, lo_y = 1e300;
    for (const auto& loop : outline.loops)
      for (const auto& p : loop) lo_x = std::min(lo_x, p.x), lo_y = std::min(lo_y, p.y);
    for (auto& loop : outline.loops)
      for (auto& p : loop) p = {p.x - lo_x + relief.origin_x_mm, p.y - lo_y + relief.origin_y_mm};
  } else {
    auto traced = outline_of_mask(relief);
    if (!traced) return std::unexpected(traced.error());
    outline = std::move(*traced);
  }
  VcarveOptions o;
  o.method = s.vcarve_method;
  o.max_depth_mm = s.max_depth_mm;
  o.clearing_tool = s.clearing_tool;
  o.pitch_mm = relief.pitch_mm;
  o.tolerance_mm = tolerance;
  o.safe_z_mm = job.safe_z_mm;
  o.cancel = job.cancel;
  return vcarve(outline, s.tool, o);
}

}  // namespace

std::vector<Error> impossible_job_problems(const JobSpec& job, const Heightfield& relief) {
  std::vector<Error> p;
  const Stock stock = stock_of(job, relief);
  const double slack = 1e-6;
  if (job.relief_x_mm + relief.width_mm() > stock.width + slack)
    add_problem(p, "relief.x_mm",
                "the relief (" + mm(relief.width_mm()) + " wide at x " + mm(job.relief_x_mm) +
                    ") does not fit the stock width " + mm(stock.width));
  if (job.relief_y_mm + relief.height_mm() > stock.height + slack)
    add_problem(p, "relief.y_mm",
                "the relief (" + mm(relief.height_mm()) + " high at y " + mm(job.relief_y_mm) +
                    ") does not fit the stock height " + mm(stock.height));
  const double depth = job.relief_top_offset_mm - static_cast<double>(height_range(relief).min);
  if (job.stock_thickness_mm > 0 && depth >= job.stock_thickness_mm)
    add_problem(p, "stock.thickness_mm",
                "the relief is " + mm(depth) + " deep, deeper than the stock (" +
                    mm(job.stock_thickness_mm) + ")");
  for (std::size_t i = 0; i < job.operations.size(); ++i) {
    const auto& op = job.operations[i];
    const std::string path = "operations[" + std::to_string(i) + "]";
    if (op.tool.diameter_mm > std::min(stock.width, stock.height) &&
        op.strategy != Strategy::vcarve)
      add_problem(p, path + ".tool",
                  "is wider (" + mm(op.tool.diameter_mm) + ") than the stock (" +
                      mm(std::min(stock.width, stock.height)) + ")");
    if (depth > op.tool.flute_length_mm)
      add_problem(
          p, path + ".tool",
          "cuts " + mm(depth) + " deep but its flute_length_mm is " + mm(op.tool.flute_length_mm));
  }
  for (auto& e : p) e.code = ErrorCode::impossible_job;
  return p;
}

Result<Toolpath> plan_job(const Heightfield& relief_in, const JobSpec& job,
                          const PlanProgress& progress) {
  if (relief_in.rows < 2 || relief_in.cols < 2 || relief_in.heights.size() != relief_in.size())
    return fail(ErrorCode::invalid_argument, "the relief needs at least 2 x 2 samples");
  if (auto problems = impossible_job_problems(job, relief_in); !problems.empty())
    return std::unexpected(detail::combine(problems, {}, "impossible job"));
  // The relief in stock coordinates: lower-left of the stock at (0, 0), stock top at z = 0.
  Heightfield relief = relief_in;
  relief.origin_x_mm = job.relief_x_mm;
  relief.origin_y_mm = job.relief_y_mm;
  if (job.relief_top_offset_mm > 0)
    for (float& h : relief.heights) h -= static_cast<float>(job.relief_top_offset_mm);
  const BorderMode border = border_of(job, relief);

  Toolpath tp;
  tp.safe_z_mm = job.safe_z_mm;
  std::map<std::string, int> numbers;  // tool name → T number by first use
  int next_number = 1;
  const std::size_t n = job.operations.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (job.cancel.cancelled()) return fail(ErrorCode::cancelled, "toolpath planning cancelled");
    const OperationSpec& s = job.operations[i];
    const auto report = [&](double f) {
      if (progress) progress((static_cast<double>(i) + std::clamp(f, 0.0, 1.0)) / n, i);
    };
    const double tol = s.tolerance_mm.value_or(job.tolerance_mm);
    Result<Operation> op = fail(ErrorCode::internal, "no strategy");
    switch (s.strategy) {
      case Strategy::raster_x:
      case Strategy::raster_y:
      case Strategy::raster_xy: {
        RasterOptions o;
        o.axis = s.strategy == Strategy::raster_x   ? RasterAxis::x
                 : s.strategy == Strategy::raster_y ? RasterAxis::y
                                                    : RasterAxis::xy;
        o.cut = s.cut;
        o.stepover_mm = s.stepover_mm;
        o.scallop_height_mm = s.scallop_mm;
        o.boundary = s.boundary;
        o.corner_split_rad = s.corner_split_rad;
        o.tolerance_mm = tol;
        o.stock_to_leave_mm = s.stock_to_leave_mm;
        o.border = border;
        o.safe_z_mm = job.safe_z_mm;
        o.progress = report;
        o.cancel = job.cancel;
        op = raster_finish(relief, s.tool, o);
        break;
      }
      case Strategy::rough: {
        RoughingOptions o;
        o.stepdown_mm = s.stepdown_mm;
        o.stepover_mm = s.stepover_mm;
        o.stock_to_leave_mm = s.stock_to_leave_mm;
        o.cut = s.cut;
        o.entry = s.entry;
        o.offset_loops = s.offset_loops;
        o.ramp_angle_deg = s.ramp_angle_deg;
        o.border = border;
        o.safe_z_mm = job.safe_z_mm;
        o.progress = report;
        o.cancel = job.cancel;
        op = rough_z_level(relief, s.tool, o);
        break;
      }
      case Strategy::waterline: {
        WaterlineOptions o;
        o.stepdown_mm = s.stepdown_mm;
        o.cut = s.cut;
        o.clear_levels = s.clear_levels;
        o.stepover_mm = s.stepover_mm;
        o.tolerance_mm = tol;
        o.cancel = job.cancel;
        o.stock_to_leave_mm = s.stock_to_leave_mm;
        o.border = border;
        o.safe_z_mm = job.safe_z_mm;
        o.progress = report;
        op = waterline_finish(relief, s.tool, o);
        break;
      }
      case Strategy::vcarve: {
        auto ops = plan_vcarve(relief, s, job, tol);
        if (!ops) {
          op = std::unexpected(ops.error());
          break;
        }
        // The clearing pass (if any) goes first as its own operation with its own tool number.
        for (std::size_t k = 0; k + 1 < ops->size(); ++k) {
          Operation& c = (*ops)[k];
          auto [it, fresh] = numbers.try_emplace(c.tool.name, next_number);
          if (fresh) ++next_number;
          c.tool_number = it->second;
          c.name = s.name + " clearing";
          tp.operations.push_back(std::move(c));
        }
        op = std::move(ops->back());
        break;
      }
    }
    if (!op && op.error().code == ErrorCode::cancelled) return std::unexpected(op.error());
    if (!op) {
      Error e = op.error();
      e.field = "operations[" + std::to_string(i) + "]";
      return std::unexpected(std::move(e));
    }
    op->name = s.name;
    if (s.tool_number > 0)
      op->tool_number = s.tool_number;
    else {
      auto [it, fresh] = numbers.try_emplace(s.tool.name, next_number);
      if (fresh) ++next_number;
      op->tool_number = it->second;
    }
    tp.operations.push_back(std::move(*op));
    report(1.0);
  }
  if (job.cancel.cancelled()) return fail(ErrorCode::cancelled, "toolpath planning cancelled");
  // Work coordinates.
  const Placement placed = place(job, relief);
  const double dx = placed.work_dx_mm, dy = placed.work_dy_mm, dz = placed.work_dz_mm;
  for (auto& op : tp.operations)
    for (auto& m : op.moves) {
      m.end = {m.end.x + dx, m.end.y + dy, m.end.z + dz};
      if (m.kind == MoveKind::arc_cw || m.kind == MoveKind::arc_ccw)
        m.center = {m.center.x + dx, m.center.y + dy, m.center.z + dz};
    }
  tp.safe_z_mm += dz;
  return tp;
}

}  // namespace basso::cam
