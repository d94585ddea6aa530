#include "basso/cam/tool.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace basso::cam {
namespace {

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

double Tool::profile(double r) const {
  const double R = radius_mm();
  r = std::clamp(r, 0.0, R);
  switch (kind) {
    case ToolKind::flat:
      return 0.0;
    case ToolKind::ball:
      return R - std::sqrt(std::max(0.0, R * R - r * r));
    case ToolKind::bull: {
      const double rc = corner_radius_mm;
      const double flat_r = R - rc;  // radius of the flat bottom
      if (r <= flat_r) return 0.0;
      const double d = r - flat_r;
      return rc - std::sqrt(std::max(0.0, rc * rc - d * d));
    }
    case ToolKind::vbit: {
      const double tip_r = tip_diameter_mm / 2.0;
      if (r <= tip_r) return 0.0;
      return (r - tip_r) / std::tan(radians(included_angle_deg) / 2.0);
    }
    case ToolKind::tapered_ball: {
      // Ball of radius rb; the cone leaves the ball tangentially at r_t = rb*cos(a),
      // where the ball's height is rb*(1 - sin(a)); beyond, the cone rises by 1/tan(a) per mm.
      const double rb = tip_diameter_mm / 2.0;
      const double a = radians(taper_half_angle_deg);
      const double r_t = rb * std::cos(a);
      if (r <= r_t) return rb - std::sqrt(std::max(0.0, rb * rb - r * r));
      return rb * (1.0 - std::sin(a)) + (r - r_t) / std::tan(a);
    }
  }
  return 0.0;
}

std::vector<Error> tool_problems(const Tool& tool) {
  std::vector<Error> out;
  const std::string name = tool.name.empty() ? "?" : tool.name;
  auto bad = [&](const char* field, std::string what) {
    Error e{ErrorCode::invalid_argument, std::move(what)};
    e.field = "tools[" + name + "]." + field;
    out.push_back(std::move(e));
  };
  if (!positive(tool.diameter_mm)) bad("diameter_mm", "must be a number > 0");
  if (!positive(tool.flute_length_mm)) bad("flute_length_mm", "must be a number > 0");
  if (!positive(tool.feed_mm_per_min)) bad("feed_mm_per_min", "must be a number > 0");
  if (!positive(tool.plunge_mm_per_min)) bad("plunge_mm_per_min", "must be a number > 0");
  if (!positive(tool.spindle_rpm)) bad("spindle_rpm", "must be a number > 0");
  if (!std::isfinite(tool.stepover_mm) || tool.stepover_mm < 0 ||
      (positive(tool.diameter_mm) && tool.stepover_mm > tool.diameter_mm))
    bad("stepover_mm", "must be between 0 (automatic) and the diameter");
  if (!positive(tool.diameter_mm)) return out;  // the shape checks below compare with it
  const double R = tool.radius_mm();
  switch (tool.kind) {
    case ToolKind::flat:
    case ToolKind::ball:
      break;
    case ToolKind::bull:
      if (!positive(tool.corner_radius_mm) || tool.corner_radius_mm > R)
        bad("corner_radius_mm", "must be > 0 and at most diameter_mm / 2");
      break;
    case ToolKind::vbit:
      if (!std::isfinite(tool.included_angle_deg) || tool.included_angle_deg <= 0 ||
          tool.included_angle_deg >= 180)
        bad("included_angle_deg", "must be the included angle, between 0 and 180 degrees");
      if (!std::isfinite(tool.tip_diameter_mm) || tool.tip_diameter_mm < 0 ||
          tool.tip_diameter_mm >= tool.diameter_mm)
        bad("tip_diameter_mm", "must be >= 0 and smaller than diameter_mm");
      break;
    case ToolKind::tapered_ball:
      if (!positive(tool.tip_diameter_mm) || tool.tip_diameter_mm > tool.diameter_mm)
        bad("tip_diameter_mm", "must be > 0 and at most diameter_mm");
      if (!std::isfinite(tool.taper_half_angle_deg) || tool.taper_half_angle_deg <= 0 ||
          tool.taper_half_angle_deg >= 90)
        bad("taper_half_angle_deg", "must be between 0 and 90 degrees");
      break;
  }
  return out;
}

Result<Tool> validate(Tool tool) {
  if (tool.name.empty()) tool.name = "?";
  auto problems = tool_problems(tool);
  if (!problems.empty()) return std::unexpected(std::move(problems.front()));
  return tool;
}

std::string_view to_string(ToolKind kind) {
  switch (kind) {
    case ToolKind::flat:
      return "flat";
    case ToolKind::ball:
      return "ball";
    case ToolKind::bull:
      return "bull";
    case ToolKind::vbit:
      return "vbit";
    case ToolKind::tapered_ball:
      return "tapered_ball";
  }
  return "flat";
}

Result<ToolKind> tool_kind_from_string(std::string_view name) {
  for (ToolKind k :
       {ToolKind::flat, ToolKind::ball, ToolKind::bull, ToolKind::vbit, ToolKind::tapered_ball})
    if (name == to_string(k)) return k;
  return fail(ErrorCode::invalid_argument,
              "unknown tool kind '" + std::string(name) +
                  "' (expected flat, ball, bull, vbit or tapered_ball)");
}

}  // namespace basso::cam
