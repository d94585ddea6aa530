#include "basso/cam/strategy/roughing.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/strategy/linking.h"
#include "basso/cam/strategy/waterline.h"
#include "strategy/raster_passes.h"

namespace basso::cam {

std::vector<double> roughing_levels(double deepest, double stepdown) {
  std::vector<double> levels;
  if (!(deepest < 0) || !(stepdown > 0)) return levels;
  for (int k = 1;; ++k) {
    const double z = -k * stepdown;
    if (z <= deepest + 1e-9) break;
    levels.push_back(z);
  }
  levels.push_back(deepest);
  return levels;
}

namespace {

// Largest gouge (mm) a link may have: the CL map and the field are float (about 2e-7 mm of
// rounding at a few mm), as waterline_repair.h allows.
constexpr double kLinkGougeTolMm = 3e-7;

Result<void> check(const RoughingOptions& o) {
  auto bad = [](std::string what) { return fail(ErrorCode::invalid_argument, std::move(what)); };
  if (!std::isfinite(o.stepdown_mm) || o.stepdown_mm <= 0) return bad("stepdown_mm must be > 0");
  if (!std::isfinite(o.stepover_mm) || o.stepover_mm < 0) return bad("stepover_mm must be >= 0");
  if (!std::isfinite(o.stock_to_leave_mm) || o.stock_to_leave_mm < 0)
    return bad("stock_to_leave_mm must be >= 0");
  if (!std::isfinite(o.ramp_angle_deg) || o.ramp_angle_deg <= 0 || o.ramp_angle_deg > 45)
    return bad("ramp_angle_deg must be > 0 and <= 45");
  if (!std::isfinite(o.safe_z_mm) || o.safe_z_mm <= 0) return bad("safe_z_mm must be > 0");
  if (!std::isfinite(o.max_stay_down_mm) || o.max_stay_down_mm < 0)
    return bad("max_stay_down_mm must be >= 0");
  return {};
}

// Constant-Z passes of one level: one per run of allowed samples of each selected line.
std::vector<Section> level_sections(const Heightfield& cl, const std::vector<int>& lines,
                                    bool along_y, double z, double z_above, bool reversible) {
  std::vector<Section> out;
  const int n = along_y ? cl.rows : cl.cols;
  for (int line : lines) {
    auto value = [&](int k) { return along_y ? cl.at(k, line) : cl.at(line, k); };
    auto point = [&](int k) {
      return along_y ? Point3{cl.x_mm(line), cl.y_mm(k), z} : Point3{cl.x_mm(k), cl.y_mm(line), z};
    };
    for (int k = 0; k < n;) {
      if (value(k) > z + 1e-9) {
        ++k;
        continue;
      }
      int e = k;
      while (e + 1 < n && value(e + 1) <= z + 1e-9) ++e;
      Section s;
      s.points = {point(k)};
      if (e > k) s.points.push_back(point(e));
      s.reversible = reversible;
      s.clear_z_mm = z_above;
      out.push_back(std::move(s));
      k = e + 1;
    }
  }
  return out;
}

// Offset-loop clearing of one level: the boundary of {CL <= z} (the field's edges included) and
// the loops inside it; oriented like waterline loops (climb: material on the cutter's right).
std::vector<Section> loop_sections(const Heightfield& cl, double z, double z_above, double stepover,
                                   CutDirection cut) {
  auto loops = iso_contours(cl, z, 1e9);  // off the field counts as blocked
  for (auto& loop : clearing_loops(cl, 0, 0, cl.rows, cl.cols, z, stepover))
    loops.push_back(std::move(loop));
  std::vector<Section> out;
  for (auto& loop : loops) {
    Section s;
    s.points = std::move(loop);
    if (cut != CutDirection::conventional) std::reverse(s.points.begin(), s.points.end());
    s.closed = true;
    s.reversible = false;
    s.clear_z_mm = z_above;
    out.push_back(std::move(s));
  }
  return out;
}

// Replace the plunge into a (two-point) pass with a back-and-forth ramp from z_above down to z.
void add_ramp(Section& s, double z_above, double angle_deg) {
  if (s.points.size() < 2) return;
  const Point3 p0 = s.points.front(), p1 = s.points.back();
  const double len = std::hypot(p1.x - p0.x, p1.y - p0.y);
  const double z = p0.z, slope = std::tan(angle_deg * std::numbers::pi / 180.0);
  if (len < 1e-9 || z_above <= z) return;
  const double dx = (p1.x - p0.x) / len, dy = (p1.y - p0.y) / len;
  std::vector<Point3> pts{{p0.x, p0.y, z_above}};
  double cz = z_above, pos = 0.0;
  bool out = true;
  int legs = 0;
  while (cz > z + 1e-12 && legs < 1000) {
    const double leg = std::min(len, (cz - z) / slope);
    pos = out ? leg : 0.0;
    cz = std::max(z, cz - leg * slope);
    pts.push_back({p0.x + dx * pos, p0.y + dy * pos, cz});
    out = !out, ++legs;
  }
  s.ramp_segments = legs;
  if (pos > 0) pts.push_back(p0);
  pts.push_back(p1);
  s.points = std::move(pts);
}

}  // namespace

Result<Operation> rough_z_level(const Heightfield& field, const Tool& tool,
                                const RoughingOptions& o) {
  if (auto ok = check(o); !ok) return std::unexpected(ok.error());
  if (auto valid = validate(tool); !valid) return std::unexpected(valid.error());
  ClMapOptions clo{.border = o.border,
                   .stock_to_leave_mm = o.stock_to_leave_mm,
                   .threads = o.threads,
                   .cancel = o.cancel};
  auto cl = cutter_location_map(field, tool, clo);
  if (!cl) return std::unexpected(cl.error());
  const double stepover = o.stepover_mm > 0 ? o.stepover_mm : tool.default_stepover_mm();
  const int step = std::max(1, static_cast<int>(std::floor(stepover / field.pitch_mm + 1e-9)));
  const auto lines = detail::pass_lines(o.along_y ? field.cols : field.rows, step);
  const double deepest = *std::min_element(cl->heights.begin(), cl->heights.end());
  const auto levels = roughing_levels(deepest, o.stepdown_mm);

  LinkOptions link{
      .safe_z_mm = o.safe_z_mm,
      .max_stay_down_mm = o.max_stay_down_mm > 0 ? o.max_stay_down_mm : 2.0 * step * field.pitch_mm,
      .feed_mm_per_min = tool.feed_mm_per_min,
      .plunge_mm_per_min = tool.plunge_mm_per_min,
      // over a gap at the height it needs rather than via safe Z (linking.h kLiftedLinkReachMm)
      .max_lifted_link_mm =
          std::max({o.max_stay_down_mm, 2.0 * tool.diameter_mm, kLiftedLinkReachMm}),
      .check_threads = o.threads};  // the exact checker below is const
  const Heightfield& map = *cl;
  // Links by the exact swept test against the relief plus the stock to leave (the model the CL
  // map samples): every link end is a lattice sample at or above its CL, and a link clear of that
  // surface cuts at most one stepdown of material (the levels above cleared the rest), as a pass.
  const auto exact = std::make_shared<const GougeChecker>(
      field, tool, GougeCheckOptions{.border = o.border, .stock_to_leave_mm = o.stock_to_leave_mm});
  const LinkCheck clear = [exact](const Point3& a, const Point3& b) {
    return exact->gouge_mm(a, b) <= kLinkGougeTolMm;
  };
  std::vector<Section> all;
  Point3 at{field.origin_x_mm, field.origin_y_mm, o.safe_z_mm};
  double above = 0.0;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    if (o.cancel.cancelled()) return fail(ErrorCode::cancelled, "roughing cancelled");
    std::vector<Section> sections;
    if (o.offset_loops) {
      sections = loop_sections(map, levels[i], above, step * field.pitch_mm, o.cut);
    } else {
      sections =
          level_sections(map, lines, o.along_y, levels[i], above, o.cut == CutDirection::zigzag);
      if (o.cut == CutDirection::climb)  // material ahead on the right: see raster_passes.cpp
        for (auto& s : sections)
          if (!o.along_y) std::reverse(s.points.begin(), s.points.end());
      if (o.cut == CutDirection::conventional && o.along_y)
        for (auto& s : sections) std::reverse(s.points.begin(), s.points.end());
    }
    order_sections(sections, at);
    if (o.entry == RoughEntry::ramp)
      for (auto& s : sections) add_ramp(s, above, o.ramp_angle_deg);
    if (!sections.empty()) at = sections.back().points.back();
    for (auto& s : sections) all.push_back(std::move(s));
    above = levels[i];
    if (o.progress) o.progress(static_cast<double>(i + 1) / levels.size());
  }
  Operation op;
  op.name = "rough";
  op.tool = tool;
  op.spindle_rpm = tool.spindle_rpm;
  if (o.cancel.cancelled()) return fail(ErrorCode::cancelled, "roughing cancelled");
  op.moves = link_sections(all, link, clear);
  return op;
}

}  // namespace basso::cam
