#pragma once
// Router bits. A Tool is its kind plus dimensions; profile(r) — the height of the cutting surface
// above the tip at radius r — is the only thing CL maps and the simulator use.

#include <string>
#include <vector>

#include "basso/base/error.h"

namespace basso::cam {

enum class ToolKind {
  flat,  // flat end mill: h(r) = 0
  ball,  // ball nose: h(r) = R - sqrt(R^2 - r^2)
  bull,  // bull nose: flat bottom, torus corner of radius corner_radius_mm
  vbit,  // V-bit: h(r) = (r - tip_r) / tan(theta/2), theta = INCLUDED angle, optional flat tip
  tapered_ball,  // ball tip of tip_diameter_mm/2, then a cone of taper_half_angle_deg, tangent
};

struct Tool {
  std::string name;  // library name, e.g. "ball6"
  ToolKind kind = ToolKind::flat;
  double diameter_mm = 6.0;           // cutting diameter at the top of the profile (> 0)
  double corner_radius_mm = 0.0;      // bull: 0 < rc <= diameter/2
  double included_angle_deg = 90.0;   // vbit: included angle, 0 < theta < 180 (a "60° V-bit")
  double tip_diameter_mm = 0.0;       // vbit: flat tip diameter (>= 0); tapered_ball: ball diameter
  double taper_half_angle_deg = 0.0;  // tapered_ball: cone half angle, 0 < a < 90
  double flute_length_mm = 25.0;      // cutting length; deeper cuts are refused (> 0)
  double feed_mm_per_min = 1500.0;    // default cutting feed (> 0)
  double plunge_mm_per_min = 500.0;   // default plunge feed (> 0)
  double spindle_rpm = 18000.0;       // default spindle speed (> 0)
  double stepover_mm = 0.0;           // default stepover; 0 = 40 % of the diameter

  double radius_mm() const { return diameter_mm / 2.0; }
  // Height of the cutter surface above its tip at radial distance r (mm), for 0 <= r <= radius.
  // Beyond the radius the cutter does not reach: callers must not ask.
  double profile(double r_mm) const;
  // Stepover to use when the job gives none.
  double default_stepover_mm() const { return stepover_mm > 0 ? stepover_mm : 0.4 * diameter_mm; }

  friend bool operator==(const Tool&, const Tool&) = default;
};

// Checks every dimension for its kind; the error names the field ("tools[ball6].diameter_mm").
Result<Tool> validate(Tool tool);
// Every problem with the tool's dimensions at once (empty = valid); same fields as validate().
std::vector<Error> tool_problems(const Tool& tool);

std::string_view to_string(ToolKind kind);
// "flat", "ball", "bull", "vbit", "tapered_ball"; unknown names are an error.
Result<ToolKind> tool_kind_from_string(std::string_view name);

}  // namespace basso::cam
