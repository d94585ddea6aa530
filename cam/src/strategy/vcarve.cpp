// V-carving (vcarve.h): clearing, then the V-bit by raster passes or along the medial axis.
#include "basso/cam/strategy/vcarve.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "basso/cam/strategy/linking.h"
#include "basso/cam/strategy/raster.h"
#include "basso/cam/strategy/roughing.h"
#include "basso/cam/strategy/waterline.h"
#include "medial_axis.h"
#include "vcarve_order.h"

namespace basso::cam {
namespace {

std::unexpected<Error> bad(std::string message) {
  return fail(ErrorCode::invalid_argument, std::move(message));
}

Result<void> check(const Tool& vbit, const VcarveOptions& o) {
  if (auto ok = validate(vbit); !ok) return std::unexpected(ok.error());
  if (vbit.kind != ToolKind::vbit)
    return bad("V-carving needs a V-bit (tool '" + vbit.name + "' is " +
               std::string(to_string(vbit.kind)) + ")");
  if (vbit.tip_diameter_mm > 0)
    return bad("V-carving needs a sharp V-bit (tool '" + vbit.name +
               "' has a flat tip): the walls would be cut wide");
  if (!std::isfinite(o.max_depth_mm) || o.max_depth_mm < 0)
    return bad("V-carve max_depth_mm must be >= 0");
  if (!std::isfinite(o.pitch_mm) || o.pitch_mm <= 0) return bad("V-carve pitch_mm must be > 0");
  if (!std::isfinite(o.tolerance_mm) || o.tolerance_mm <= 0)
    return bad("V-carve tolerance_mm must be > 0");
  if (!std::isfinite(o.safe_z_mm) || o.safe_z_mm <= 0) return bad("V-carve safe_z_mm must be > 0");
  if (o.clearing_tool) {
    if (auto ok = validate(*o.clearing_tool); !ok) return std::unexpected(ok.error());
    if (o.clearing_tool->kind != ToolKind::flat)
      return bad("the V-carve clearing tool must be a flat end mill (tool '" +
                 o.clearing_tool->name + "' is " + std::string(to_string(o.clearing_tool->kind)) +
                 ")");
  }
  return {};
}

Operation operation(std::string name, const Tool& tool, std::vector<Move> moves) {
  Operation op;
  op.name = std::move(name);
  op.tool = tool;
  op.spindle_rpm = tool.spindle_rpm;
  op.moves = std::move(moves);
  return op;
}

// The floor (d > r_max) with the flat end mill: one Z level at the floor depth, offset loops.
Result<Operation> clear_floor(const Heightfield& target, const Tool& flat, double floor_depth,
                              const VcarveOptions& o) {
  RoughingOptions r;
  r.stepdown_mm = floor_depth;
  r.stock_to_leave_mm = 0.0;
  r.border = BorderMode::stock_top;
  r.offset_loops = flat.default_stepover_mm() > target.pitch_mm;
  r.safe_z_mm = o.safe_z_mm;
  r.cancel = o.cancel;
  auto op = rough_z_level(target, flat, r);
  if (op) op->name = "vcarve clearing";
  return op;
}

// Centreline sections from the medial axis (depth clipped at r_max, with the crossing points).
std::vector<Section> centreline_sections(const std::vector<detail::MedialChain>& chains,
                                         double r_max, double t) {
  std::vector<Section> out;
  for (const auto& chain : chains) {
    Section s;
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const auto& m = chain[k];
      if (k > 0 && (chain[k - 1].clearance - r_max) * (m.clearance - r_max) < 0) {
        const auto& p = chain[k - 1];
        const double f = (r_max - p.clearance) / (m.clearance - p.clearance);
        s.points.push_back({p.x + f * (m.x - p.x), p.y + f * (m.y - p.y), -r_max / t});
      }
      s.points.push_back({m.x, m.y, -std::min(m.clearance, r_max) / t});
    }
    out.push_back(std::move(s));
  }
  return out;
}

// The loops at d = r_max around the floor, from the target's distance field, at floor depth.
void add_floor_loops(const Heightfield& target, double r_max, double t, std::vector<Section>& out) {
  Heightfield d = target;
  for (std::size_t i = 0; i < d.size(); ++i)
    d.heights[i] = d.mask[i] ? static_cast<float>(-target.heights[i] * t) : -1.0f;
  for (auto& loop : iso_contours(d, r_max * (1 - 1e-6), -1.0)) {
    Section s{.closed = true};
    for (const auto& p : loop) s.points.push_back({p.x, p.y, -r_max / t});
    out.push_back(std::move(s));
  }
}

Result<Operation> vbit_raster(const Heightfield& target, const Tool& vbit, const VcarveOptions& o) {
  RasterOptions r;
  r.stepover_mm = o.pitch_mm;
  r.tolerance_mm = std::min(o.tolerance_mm, 0.01);
  r.border = BorderMode::stock_top;
  r.boundary = MachiningBoundary::relief;
  r.safe_z_mm = o.safe_z_mm;
  r.cancel = o.cancel;
  auto op = raster_finish(target, vbit, r);
  if (op) op->name = "vcarve raster";
  return op;
}

Operation vbit_centreline(std::vector<Section> sections, const Outline& outline, const Tool& vbit,
                          const VcarveOptions& o) {
  detail::order_sections_by_grid(sections,
                                 {outline.loops[0][0].x, outline.loops[0][0].y, o.safe_z_mm});
  // Chains meet at medial vertices: a next section starting where the last ended is joined at
  // depth.
  LinkOptions link{.safe_z_mm = o.safe_z_mm,
                   .max_stay_down_mm = 1e-6,
                   .feed_mm_per_min = vbit.feed_mm_per_min,
                   .plunge_mm_per_min = vbit.plunge_mm_per_min};
  auto moves = link_sections(
      sections, link, [](const Point3& a, const Point3& b) { return std::abs(a.z - b.z) < 1e-9; });
  return operation("vcarve centreline", vbit, std::move(moves));
}

}  // namespace

Result<std::vector<Operation>> vcarve(const Outline& outline, const Tool& vbit,
                                      const VcarveOptions& o) {
  if (auto ok = check(vbit, o); !ok) return std::unexpected(ok.error());
  if (auto ok = check_outline(outline); !ok) return std::unexpected(ok.error());
  const double t = std::tan(vbit.included_angle_deg * std::numbers::pi / 360.0);
  const double r_max = vcarve_max_half_width_mm(vbit, o);
  const auto cancelled = [&] { return fail(ErrorCode::cancelled, "V-carving cancelled"); };
  // The vector method needs the grid only when a floor exists (deepest clearance > r_max).
  std::vector<detail::MedialChain> chains;
  bool floor = o.method == VcarveMethod::raster;
  if (o.method == VcarveMethod::vector) {
    auto axis = detail::medial_axis(detail::oriented_segments(outline), o.tolerance_mm * t);
    if (!axis) return std::unexpected(axis.error());
    chains = std::move(*axis);
    for (const auto& c : chains)
      for (const auto& m : c) floor |= m.clearance > r_max * (1 + 1e-9);
    if (floor && !o.clearing_tool)
      return bad(
          "the outline is wider than the V-bit can carve (2 r_max = " + std::to_string(2 * r_max) +
          " mm): give a clearing tool (a flat end mill) or use the raster method");
  }
  if (o.cancel.cancelled()) return cancelled();
  std::optional<Heightfield> target;
  if (floor) {
    auto grid = vcarve_target(outline, vbit, o);
    if (!grid) return std::unexpected(grid.error());
    target = std::move(*grid);
  }
  std::vector<Operation> ops;
  if (floor && o.clearing_tool) {
    auto op = clear_floor(*target, *o.clearing_tool, r_max / t, o);
    if (!op) return std::unexpected(op.error());
    ops.push_back(std::move(*op));
  }
  if (o.cancel.cancelled()) return cancelled();
  if (o.method == VcarveMethod::raster) {
    auto op = vbit_raster(*target, vbit, o);
    if (!op) return std::unexpected(op.error());
    ops.push_back(std::move(*op));
    return ops;
  }
  auto sections = centreline_sections(chains, r_max, t);
  if (floor) add_floor_loops(*target, r_max, t, sections);
  ops.push_back(vbit_centreline(std::move(sections), outline, vbit, o));
  return ops;
}

}  // namespace basso::cam
