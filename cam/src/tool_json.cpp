#include "tool_json.h"

#include <cmath>
#include <string_view>

namespace basso::cam::detail {

Tool tool_from_json(const nlohmann::json& j, const std::string& path, const Tool& defaults,
                    Problems& problems) {
  Tool tool = defaults;
  if (!j.is_object()) {
    problems.add(path, "must be an object (a tool) or a library tool name");
    return tool;
  }
  unknown_keys(j, path,
               {"name", "kind", "diameter_mm", "corner_radius_mm", "included_angle_deg",
                "tip_diameter_mm", "taper_half_angle_deg", "flute_length_mm", "feed_mm_per_min",
                "plunge_mm_per_min", "spindle_rpm", "stepover_mm"},
               problems, "is not a tool field");
  read_string(j, "name", path, tool.name, problems);
  if (auto it = j.find("kind"); it != j.end()) {
    if (!it->is_string()) {
      problems.add(path + ".kind", "must be a string");
    } else if (auto kind = tool_kind_from_string(it->get<std::string>())) {
      tool.kind = *kind;
    } else {
      problems.add(path + ".kind", kind.error().message);
    }
  } else if (defaults.name.empty()) {
    problems.add(path + ".kind", "is required (flat, ball, bull, vbit or tapered_ball)");
  }
  if (defaults.name.empty() && !j.contains("diameter_mm"))
    problems.add(path + ".diameter_mm", "is required");
  read_number(j, "diameter_mm", path, tool.diameter_mm, problems);
  read_number(j, "corner_radius_mm", path, tool.corner_radius_mm, problems);
  read_number(j, "included_angle_deg", path, tool.included_angle_deg, problems);
  read_number(j, "tip_diameter_mm", path, tool.tip_diameter_mm, problems);
  read_number(j, "taper_half_angle_deg", path, tool.taper_half_angle_deg, problems);
  read_number(j, "flute_length_mm", path, tool.flute_length_mm, problems);
  read_number(j, "feed_mm_per_min", path, tool.feed_mm_per_min, problems);
  read_number(j, "plunge_mm_per_min", path, tool.plunge_mm_per_min, problems);
  read_number(j, "spindle_rpm", path, tool.spindle_rpm, problems);
  read_number(j, "stepover_mm", path, tool.stepover_mm, problems);
  for (auto& e : tool_problems(tool)) {
    const auto dot = e.field.rfind('.');
    problems.add(path + e.field.substr(dot), std::move(e.message));
  }
  return tool;
}

}  // namespace basso::cam::detail
