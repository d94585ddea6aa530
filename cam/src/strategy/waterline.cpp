#include "basso/cam/strategy/waterline.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <thread>

#include "basso/base/parallel.h"
#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/strategy/linking.h"
#include "strategy/waterline_repair.h"

namespace basso::cam {
namespace {

Result<void> check(const WaterlineOptions& o) {
  auto bad = [](std::string what) { return fail(ErrorCode::invalid_argument, std::move(what)); };
  if (!std::isfinite(o.stepdown_mm) || o.stepdown_mm <= 0) return bad("stepdown_mm must be > 0");
  if (!std::isfinite(o.tolerance_mm) || o.tolerance_mm < 0) return bad("tolerance_mm must be >= 0");
  if (!std::isfinite(o.safe_z_mm) || o.safe_z_mm <= 0) return bad("safe_z_mm must be > 0");
  if (!std::isfinite(o.max_stay_down_mm) || o.max_stay_down_mm < 0)
    return bad("max_stay_down_mm must be >= 0");
  if (!std::isfinite(o.stepover_mm) || o.stepover_mm < 0) return bad("stepover_mm must be >= 0");
  return {};
}

}  // namespace

Result<Heightfield> padded_cl_map(const Heightfield& field, const Tool& tool,
                                  const ClMapOptions& options) {
  if (field.rows < 1 || field.cols < 1 || field.heights.size() != field.size() ||
      !(field.pitch_mm > 0))
    return fail(ErrorCode::invalid_argument, "CL map of an empty or inconsistent heightfield");
  const double reach_mm = tool.radius_mm() + std::max(0.0, options.stock_to_leave_mm);
  const int reach = static_cast<int>(std::ceil(reach_mm / field.pitch_mm)) + 2;
  Heightfield e(field.rows + 2 * reach, field.cols + 2 * reach, field.pitch_mm);
  e.origin_x_mm = field.origin_x_mm - reach * field.pitch_mm;
  e.origin_y_mm = field.origin_y_mm - reach * field.pitch_mm;
  float low = 0.0f;
  for (float h : field.heights) low = std::min(low, h);
  // "No material": far below everything, so that marching squares puts a contour that crosses
  // from the relief's reach into the padding at the last reached sample, where the exact repair
  // finds the cliff (the CL drops to nothing where the cutter's rim leaves the relief).
  const float pad = options.border == BorderMode::stock_top ? 0.0f : low - 1e6f;
  std::fill(e.heights.begin(), e.heights.end(), pad);
  for (int r = 0; r < field.rows; ++r)
    std::copy_n(field.heights.begin() + static_cast<std::ptrdiff_t>(field.index(r, 0)), field.cols,
                e.heights.begin() + static_cast<std::ptrdiff_t>(e.index(r + reach, reach)));
  ClMapOptions o = options;
  o.border = BorderMode::open_air;  // the padding itself models the border
  auto cl = cutter_location_map(e, tool, o);
  if (!cl) return std::unexpected(cl.error());
  cl->origin_x_mm = e.origin_x_mm;
  cl->origin_y_mm = e.origin_y_mm;
  return cl;
}

namespace {

// fn(0), ..., fn(n - 1) on up to `threads` threads (the caller's included), in any order.
template <class Fn>
void each_in_parallel(std::size_t n, int threads, const Fn& fn) {
  const ThreadExecutor executor(threads);
  parallel_for(static_cast<int>(n),
               [&](int begin, int end, int) {
                 for (int i = begin; i < end; ++i) fn(static_cast<std::size_t>(i));
               },
               {.chunk = 1, .executor = &executor});
}

// Clear of cliffs by 1 um (G-code rounding), or less on a very fine grid.
double cliff_margin_mm(const Heightfield& field) { return std::min(1e-3, 0.005 * field.pitch_mm); }

// The deepest CL over the field's own samples (the padding ring is `pad` samples wide).
double deepest_over_field(const Heightfield& map, int pad, int rows, int cols) {
  double deepest = 0.0;
  for (int r = pad; r < pad + rows; ++r)
    for (int c = pad; c < pad + cols; ++c)
      deepest = std::min(deepest, static_cast<double>(map.at(r, c)));
  return deepest;
}

}  // namespace

Result<std::vector<WaterlineLevel>> waterline_levels(const Heightfield& field, const Tool& tool,
                                                     const WaterlineOptions& o) {
  if (auto ok = check(o); !ok) return std::unexpected(ok.error());
  if (auto valid = validate(tool); !valid) return std::unexpected(valid.error());
  auto cl = padded_cl_map(field, tool,
                          {.border = o.border,
                           .stock_to_leave_mm = o.stock_to_leave_mm,
                           .threads = o.threads,
                           .cancel = o.cancel});
  if (!cl) return std::unexpected(cl.error());
  const Heightfield& map = *cl;
  const int pad = (map.cols - field.cols) / 2;  // padded_cl_map pads evenly
  // Beyond the padded map: nothing (open air) or more uncut stock (stock top, z = 0 > every level).
  const double map_low = *std::min_element(map.heights.begin(), map.heights.end());
  const double outside = o.border == BorderMode::stock_top ? 1.0 : map_low - 1.0;
  // Below the field's deepest CL a level cuts nothing: in open air its loops would only ride
  // round the relief in empty space (and, at a cliff, graze its edge).
  const double deepest = deepest_over_field(map, pad, field.rows, field.cols);
  std::vector<double> levels;
  for (int k = 1; - k * o.stepdown_mm > deepest + 1e-9; ++k) levels.push_back(-k * o.stepdown_mm);

  const GougeCheckOptions exact{.border = o.border, .stock_to_leave_mm = o.stock_to_leave_mm};
  const GougeChecker moves(field, tool, exact);
  const detail::PointCl points(field, tool, exact);
  const detail::LoopChecks gouge{moves, points, cliff_margin_mm(field), field.pitch_mm};
  const double clear_step = o.stepover_mm > 0 ? o.stepover_mm : tool.default_stepover_mm();
  // A repair's midpoint may rise a quarter of the chord tolerance (as the raster's band).
  const detail::RepairOptions contour{
      .tolerance_mm = o.tolerance_mm,
      .free_on_right = true,
      .lift_cap_mm = o.tolerance_mm > 0 ? 0.25 * o.tolerance_mm : 0.0025};
  detail::RepairOptions offset = contour;
  offset.free_on_right = false;  // offset loops keep the blocked side on their right
  const int threads = o.threads > 0 ? o.threads : current_executor().concurrency();
  // 1. Each level's raw loops (marching squares, offset loop candidates), levels in parallel.
  struct RawLevel {
    std::vector<detail::VertexLoop> contours;
    std::vector<std::vector<Point3>> offsets;
  };
  std::vector<RawLevel> raw(levels.size());
  each_in_parallel(levels.size(), threads, [&](std::size_t i) {
    if (o.cancel.cancelled()) return;
    raw[i].contours = detail::iso_contour_vertices(map, levels[i], outside);
    if (o.clear_levels)
      raw[i].offsets = detail::offset_loop_candidates(map, pad, pad, field.rows, field.cols,
                                                      levels[i], clear_step);
  });
  const auto cancelled = [] { return fail(ErrorCode::cancelled, "waterline cancelled"); };
  if (o.cancel.cancelled()) return cancelled();
  // 2. Every loop of every level repaired, loops in parallel (levels differ much in size).
  struct Task {
    std::size_t level, index;
    bool offset;
  };
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    for (std::size_t k = 0; k < raw[i].contours.size(); ++k) tasks.push_back({i, k, false});
    for (std::size_t k = 0; k < raw[i].offsets.size(); ++k) tasks.push_back({i, k, true});
  }
  std::vector<std::vector<Point3>> repaired(tasks.size());
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  each_in_parallel(tasks.size(), threads, [&](std::size_t t) {
    if (o.cancel.cancelled()) return;
    const Task& task = tasks[t];
    repaired[t] =
        task.offset ? detail::repair_loop(raw[task.level].offsets[task.index], gouge, offset)
                    : detail::repair_contour(raw[task.level].contours[task.index], gouge, contour);
    const std::size_t d = done.fetch_add(1) + 1;
    if (o.progress && (d % 16 == 0 || d == tasks.size())) {
      std::lock_guard lock(progress_mutex);
      o.progress(static_cast<double>(d) / tasks.size());
    }
  });
  if (o.cancel.cancelled()) return cancelled();
  // 3. In order: per level its contours, then its offset loops.
  std::vector<WaterlineLevel> out(levels.size());
  for (std::size_t i = 0; i < levels.size(); ++i) out[i].z_mm = levels[i];
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    auto& loop = repaired[t];
    if (loop.size() < 3) continue;
    // iso_contours keeps CL > z on the left; climb milling wants the material on the right.
    if (o.cut != CutDirection::conventional) std::reverse(loop.begin(), loop.end());
    out[tasks[t].level].loops.push_back(std::move(loop));
  }
  if (o.progress) o.progress(1.0);
  return out;
}

Result<Operation> waterline_finish(const Heightfield& field, const Tool& tool,
                                   const WaterlineOptions& o) {
  auto levels = waterline_levels(field, tool, o);
  if (!levels) return std::unexpected(levels.error());
  std::vector<Section> all;
  Point3 at{field.origin_x_mm, field.origin_y_mm, o.safe_z_mm};
  for (auto& level : *levels) {
    std::vector<Section> sections;
    for (auto& loop : level.loops) {
      Section s;
      s.points = std::move(loop);
      s.closed = true;
      s.reversible = false;
      sections.push_back(std::move(s));
    }
    order_sections(sections, at);
    if (!sections.empty()) at = sections.back().points.back();
    for (auto& s : sections) all.push_back(std::move(s));
  }
  LinkOptions link{
      .safe_z_mm = o.safe_z_mm,
      .max_stay_down_mm = o.max_stay_down_mm > 0 ? o.max_stay_down_mm : tool.diameter_mm,
      .feed_mm_per_min = tool.feed_mm_per_min,
      .plunge_mm_per_min = tool.plunge_mm_per_min,
      // over a gap at the height it needs rather than via safe Z (linking.h kLiftedLinkReachMm)
      .max_lifted_link_mm =
          std::max({o.max_stay_down_mm, 2.0 * tool.diameter_mm, kLiftedLinkReachMm}),
      .check_threads = o.threads};  // the checkers below are const
  // Links join two loop points (gouge-free positions), so the clear-ends test is exact; they
  // must also keep clear of cliffs (LoopChecks).
  struct LinkChecks {
    GougeChecker moves;
    detail::PointCl points;
  };
  const GougeCheckOptions exact{.border = o.border, .stock_to_leave_mm = o.stock_to_leave_mm};
  auto checks = std::make_shared<const LinkChecks>(
      LinkChecks{GougeChecker(field, tool, exact), detail::PointCl(field, tool, exact)});
  const double margin = cliff_margin_mm(field), pitch = field.pitch_mm;
  const LinkCheck clear = [checks, margin, pitch](const Point3& a, const Point3& b) {
    return detail::robust_clear({checks->moves, checks->points, margin, pitch}, a, b);
  };
  Operation op;
  op.name = "waterline";
  op.tool = tool;
  op.spindle_rpm = tool.spindle_rpm;
  op.moves = link_sections(all, link, clear);
  return op;
}

}  // namespace basso::cam
